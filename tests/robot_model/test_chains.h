#pragma once

// Small hand-written URDFs whose poses can be worked out on paper.

namespace designate::testing {

// base --(j1: revolute about z, at z=0.5)--> upper --(j2: revolute about y, at x=1)--> fore
//   --(slide: prismatic along x, at x=0.5)--> hand --(tool_mount: fixed, at x=0.1, yaw 90 deg)-->
//   tool
// plus spin: a continuous joint on hand about x, and follower: mimics j1 with factor 2, offset 0.1.
inline constexpr char kPlanarArmUrdf[] = R"(<?xml version="1.0"?>
<robot name="test_arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="hand"/>
  <link name="tool"/>
  <link name="spinner"/>
  <link name="follower_link"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="10"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="2.5" effort="10"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="fore"/><child link="hand"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" velocity="0.1" effort="10"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="hand"/><child link="spinner"/>
    <axis xyz="1 0 0"/><limit velocity="3" effort="1"/>
  </joint>
  <joint name="follower" type="revolute">
    <parent link="base"/><child link="follower_link"/>
    <axis xyz="0 0 1"/><limit lower="-5" upper="5" velocity="1" effort="1"/>
    <mimic joint="j1" multiplier="2" offset="0.1"/>
  </joint>
</robot>
)";

}  // namespace designate::testing
