# The built-in simulated EOD rig: the hardware_gateway section used when a config file gives
# none. A config's own hardware_gateway section replaces these keys one by one (see
# docs/hardware_gateway.md); with its own robot.urdf_file, the devices below are dropped.
time_scale: 1.0
seed: 1
scene: objects_on_ground
robot:
  urdf_file: ""                 # empty: the built-in rigs/eod_rig.urdf
  arm_base_link: arm_base_link
  arm_tip_link: arm_end_effector
  ground: {point: [0, 0, 0], normal: [0, 0, 1]}   # in the URDF root frame
  initial_joint_state:
    # Stowed folded back toward the mast, below the mast and chassis cameras' views: past the
    # shoulder no link hides the ground ahead (tests/kinematics/rig_pose_test.cc checks that and
    # that it is collision-free).
    arm_joint_1: -0.1
    arm_joint_2: -1.4
    arm_joint_3: -2.0
    arm_joint_4: 0.0
    arm_joint_5: -1.5
    arm_joint_6: 0.0
    ptu_pan: 0.0
    ptu_tilt: 0.3
end_effector: {pitch_method: 2, pitch_value: 0.35, tip_link: arm_end_effector}
pan_tilt: {id: ptu, driver: sim, pan_joint: ptu_pan, tilt_joint: ptu_tilt, max_acceleration: 4.0, control_period_s: 0.01}
range_sensor:
  id: lidar
  driver: sim
  frame_id: lidar_link
  scan_speed: 0.35              # rad/s of tilt while sweeping
  default_tilt_center: 0.45
  default_tilt_range: 0.7
arm: {id: arm, driver: sim, control_period_s: 0.01}
cameras:
  - {id: mast_camera, driver: sim, frame_id: mast_camera_optical_frame, width: 1280, height: 720,
     fx: 920.0, fy: 920.0, cx: 640.0, cy: 360.0, distortion: [-0.08, 0.03, 0.0, 0.0, 0.0], rate_hz: 10}
  - {id: chassis_camera, driver: sim, frame_id: chassis_camera_optical_frame, width: 1280, height: 720,
     fx: 700.0, fy: 700.0, cx: 640.0, cy: 360.0, distortion: [-0.15, 0.05, 0.0, 0.0, 0.0], rate_hz: 10}
  - {id: wrist_camera, driver: sim, frame_id: wrist_camera_optical_frame, width: 640, height: 480,
     fx: 500.0, fy: 500.0, cx: 320.0, cy: 240.0, distortion: [0.0, 0.0, 0.0, 0.0, 0.0], rate_hz: 10}
# A wheeled cart (about a small EOD robot's size and speed): the URDF gains the odometry frame
# `odom` above base_link, with the planar joints base_x, base_y, base_yaw.
base: {id: base, driver: sim, odom_frame: odom,
       footprint: [[0.45, -0.36], [0.45, 0.36], [-0.45, 0.36], [-0.45, -0.36]],
       max_speed: 0.5, max_yaw_rate: 0.8, max_acceleration: 0.5, max_yaw_acceleration: 1.0,
       control_period_s: 0.02, watchdog_s: 0.5, max_drive_m: 20}
