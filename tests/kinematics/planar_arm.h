#pragma once

// A small planar arm whose geometry can be reasoned about, and a wall of voxels in its way.

#include "libs/kinematics/collision_checker.h"

namespace designate::testing {

// Three revolute joints about z, links along x at 0.15 m above the ground: 0.5, 0.4, 0.2 m long,
// cylinders of radius 0.03. Reach 1.1 m.
inline constexpr char kPlanarArm[] = R"(<robot name="planar3">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0.25 0 0" rpy="0 1.5707963 0"/>
    <geometry><cylinder radius="0.03" length="0.5"/></geometry></collision></link>
  <link name="l2"><collision><origin xyz="0.2 0 0" rpy="0 1.5707963 0"/>
    <geometry><cylinder radius="0.03" length="0.4"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0.1 0 0" rpy="0 1.5707963 0"/>
    <geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.15"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1.0" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1.5" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2.0" effort="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0.2 0 0"/></joint>
</robot>)";

/// A wall of voxels across the +x axis, 0.6-0.8 m out, at the arm's height.
inline kinematics::Environment Wall() {
  kinematics::Environment environment;
  environment.resolution_m = 0.05;
  for (double x = 0.625; x < 0.8; x += 0.05) {
    for (double y = -0.075; y < 0.1; y += 0.05) {
      for (double z = 0.075; z < 0.25; z += 0.05) environment.voxel_centers_B.emplace_back(x, y, z);
    }
  }
  return environment;
}

}  // namespace designate::testing
