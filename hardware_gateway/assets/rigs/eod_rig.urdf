<?xml version="1.0"?>
<!-- The simulated EOD rig (docs/hardware_gateway.md): a wheeled cart carrying a Jaco-like 6-DoF arm,
     a PTU-D46-like pan-tilt unit with a UTM-30LX-EW-like lidar on a mast, three cameras, and the
     mounts of the variants' RGB-D camera and 3D lidar.
     Written for this project. The arm follows Kinova's published Jaco link lengths (D1 0.2755,
     D2 0.41, e2 0.0098, D3 0.2073, D4 = D5 0.0743, D6 0.1687 m) with the curved wrist simplified
     to roll-pitch-roll; joint speeds are the Jaco's (36 and 48 deg/s). Frames follow ROS: x
     forward, z up; camera optical frames z forward, x right, y down. base_link lies on the ground
     under the cart's centre. -->
<robot name="eod_rig">
  <material name="olive"><color rgba="0.33 0.37 0.22 1"/></material>
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="grey"><color rgba="0.45 0.45 0.47 1"/></material>

  <!-- Cart -->
  <link name="base_link">
    <collision><origin xyz="0 0 0.225"/><geometry><box size="0.9 0.6 0.25"/></geometry></collision>
    <collision><origin xyz="0.3 0.33 0.1" rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry></collision>
    <collision><origin xyz="0.3 -0.33 0.1" rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry></collision>
    <collision><origin xyz="-0.3 0.33 0.1" rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry></collision>
    <collision><origin xyz="-0.3 -0.33 0.1" rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry></collision>
  </link>

  <!-- Mast with the pan-tilt unit and the lidar on top, a camera below the PTU -->
  <link name="mast_link">
    <collision><origin xyz="0 0 0.4"/><geometry><cylinder radius="0.03" length="0.8"/></geometry></collision>
  </link>
  <joint name="mast_mount" type="fixed">
    <parent link="base_link"/><child link="mast_link"/><origin xyz="-0.3 0 0.35"/>
  </joint>
  <link name="ptu_base_link">
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.08 0.1 0.06"/></geometry></collision>
  </link>
  <joint name="ptu_mount" type="fixed">
    <parent link="mast_link"/><child link="ptu_base_link"/><origin xyz="0 0 0.8"/>
  </joint>
  <link name="ptu_pan_link">
    <collision><origin xyz="0 0 0.04"/><geometry><box size="0.06 0.12 0.04"/></geometry></collision>
  </link>
  <!-- PTU-D46: pan +-159 deg; tilt 47 deg down (positive, about +y) to 31 deg up. -->
  <joint name="ptu_pan" type="revolute">
    <parent link="ptu_base_link"/><child link="ptu_pan_link"/><origin xyz="0 0 0.06"/>
    <axis xyz="0 0 1"/><limit lower="-2.775" upper="2.775" velocity="2.0" effort="10"/>
  </joint>
  <link name="ptu_tilt_link"/>
  <joint name="ptu_tilt" type="revolute">
    <parent link="ptu_pan_link"/><child link="ptu_tilt_link"/><origin xyz="0 0 0.07"/>
    <axis xyz="0 1 0"/><limit lower="-0.541" upper="0.820" velocity="2.0" effort="10"/>
  </joint>
  <!-- Scan plane: the lidar frame's x-y plane; beams from -135 to +135 deg about its z. -->
  <link name="lidar_link">
    <collision><origin xyz="0 0 -0.02"/><geometry><box size="0.06 0.06 0.087"/></geometry></collision>
  </link>
  <joint name="lidar_mount" type="fixed">
    <parent link="ptu_tilt_link"/><child link="lidar_link"/><origin xyz="0.02 0 0.05"/>
  </joint>
  <!-- Mounts of the rig variants' 3D sensors (rigs/variants/): an RGB-D camera on top of the
       lidar on the PTU (clear of the PTU's own body at every tilt), and a spinning 3D lidar on the
       mast's front pitched 0.6 rad down. -->
  <link name="ptu_rgbd_link"/>
  <joint name="ptu_rgbd_mount" type="fixed">
    <parent link="ptu_tilt_link"/><child link="ptu_rgbd_link"/><origin xyz="0.04 0 0.11"/>
  </joint>
  <link name="ptu_rgbd_optical_frame"/>
  <joint name="ptu_rgbd_optical" type="fixed">
    <parent link="ptu_rgbd_link"/><child link="ptu_rgbd_optical_frame"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="mast_lidar3d_link"/>
  <joint name="mast_lidar3d_mount" type="fixed">
    <parent link="mast_link"/><child link="mast_lidar3d_link"/><origin xyz="0.06 0 0.55" rpy="0 0.6 0"/>
  </joint>
  <link name="mast_camera_link">
    <collision><origin xyz="-0.03 0 0"/><geometry><box size="0.08 0.06 0.06"/></geometry></collision>
  </link>
  <joint name="mast_camera_mount" type="fixed">
    <parent link="mast_link"/><child link="mast_camera_link"/><origin xyz="0.06 0 0.70" rpy="0 0.45 0"/>
  </joint>
  <link name="mast_camera_optical_frame"/>
  <joint name="mast_camera_optical" type="fixed">
    <parent link="mast_camera_link"/><child link="mast_camera_optical_frame"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- Chassis camera on the cart's front corner -->
  <link name="chassis_camera_link"/>
  <joint name="chassis_camera_mount" type="fixed">
    <parent link="base_link"/><child link="chassis_camera_link"/><origin xyz="0.46 -0.22 0.32" rpy="0 0.25 0"/>
  </joint>
  <link name="chassis_camera_optical_frame"/>
  <joint name="chassis_camera_optical" type="fixed">
    <parent link="chassis_camera_link"/><child link="chassis_camera_optical_frame"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- Jaco-like arm on the cart's top front -->
  <link name="arm_base_link">
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.05" length="0.15"/></geometry></collision>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/><child link="arm_base_link"/><origin xyz="0.3 0 0.35"/>
  </joint>
  <link name="arm_link_1">
    <collision><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.045" length="0.12"/></geometry></collision>
  </link>
  <joint name="arm_joint_1" type="continuous">
    <parent link="arm_base_link"/><child link="arm_link_1"/><origin xyz="0 0 0.1535"/>
    <axis xyz="0 0 1"/><limit velocity="0.628" effort="40"/>
  </joint>
  <link name="arm_link_2">
    <collision><origin xyz="0 0 0.205"/><geometry><cylinder radius="0.04" length="0.35"/></geometry></collision>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/><child link="arm_link_2"/><origin xyz="0 0 0.122"/>
    <axis xyz="0 1 0"/><limit lower="-2.35" upper="2.35" velocity="0.628" effort="80"/>
  </joint>
  <link name="arm_link_3">
    <collision><origin xyz="0 0 0.11"/><geometry><cylinder radius="0.035" length="0.16"/></geometry></collision>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/><child link="arm_link_3"/><origin xyz="0 -0.0098 0.41"/>
    <axis xyz="0 1 0"/><limit lower="-2.7" upper="2.7" velocity="0.628" effort="40"/>
  </joint>
  <link name="arm_link_4">
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.033" length="0.05"/></geometry></collision>
  </link>
  <joint name="arm_joint_4" type="continuous">
    <parent link="arm_link_3"/><child link="arm_link_4"/><origin xyz="0 0 0.2073"/>
    <axis xyz="0 0 1"/><limit velocity="0.838" effort="20"/>
  </joint>
  <link name="arm_link_5">
    <collision><origin xyz="0 0 0.04"/><geometry><sphere radius="0.035"/></geometry></collision>
  </link>
  <joint name="arm_joint_5" type="continuous">
    <parent link="arm_link_4"/><child link="arm_link_5"/><origin xyz="0 0 0.0743"/>
    <axis xyz="0 1 0"/><limit velocity="0.838" effort="20"/>
  </joint>
  <link name="arm_link_6">
    <!-- Three-finger hand as a box (palm and fingers together). -->
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.08 0.1 0.13"/></geometry></collision>
  </link>
  <joint name="arm_joint_6" type="continuous">
    <parent link="arm_link_5"/><child link="arm_link_6"/><origin xyz="0 0 0.0743"/>
    <axis xyz="0 0 1"/><limit velocity="0.838" effort="20"/>
  </joint>
  <link name="arm_end_effector"/>
  <joint name="arm_end_effector_mount" type="fixed">
    <parent link="arm_link_6"/><child link="arm_end_effector"/><origin xyz="0 0 0.1687"/>
  </joint>
  <link name="wrist_camera_link"/>
  <joint name="wrist_camera_mount" type="fixed">
    <parent link="arm_link_6"/><child link="wrist_camera_link"/><origin xyz="0.06 0 0.06" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="wrist_camera_optical_frame"/>
  <joint name="wrist_camera_optical" type="fixed">
    <parent link="wrist_camera_link"/><child link="wrist_camera_optical_frame"/>
    <origin rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
