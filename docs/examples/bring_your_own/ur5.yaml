# Bring your own robot (docs/bring_your_own_robot.md), step 1: a stock UR5 URDF (ur5.urdf beside
# this file) with a fixed RGB-D camera, in the simulated default scene. One file for every
# executable: the gateway reads its section, perception and kinematics take the robot from the
# gateway. Run: designate-allinone --config ur5.yaml
server: {internal_listen: "127.0.0.1:50054"}  # the gateway, for designate-cli record
hardware_gateway:
  time_scale: 1                   # real time; 0 runs the simulated devices instantly.
  scene: objects_on_ground        # the built-in scene, in the frame `world` below.
  robot:
    urdf_file: ur5.urdf           # relative paths resolve against this file's folder.
    arm_base_link: base_link
    arm_tip_link: tool0
    # Frames the URDF lacks, added as fixed links (no URDF edit): the robot placed in a world
    # frame (on a 15 cm riser), the camera on a tripod, and its optical frame (z forward).
    static_transforms:
      - {parent: world, child: base_link, xyz: [0.55, 0.0, 0.15]}
      - {parent: world, child: camera_link, xyz: [0.25, -0.55, 0.95], rpy: [0, 0.70, 0.653]}
      - {parent: camera_link, child: camera_optical, rpy: [-1.5707963, 0, -1.5707963]}
    ground: {point: [0, 0, 0], normal: [0, 0, 1]}                     # in `world`.
    initial_joint_state: {shoulder_lift_joint: -1.5708, wrist_1_joint: -1.5708}  # upright.
  end_effector: {pitch_method: 2, pitch_value: 0.3, tip_link: tool0}
  arm: {id: arm, driver: sim}
  cameras:
    - {id: camera, driver: sim, frame_id: camera_optical, width: 640, height: 480,
       fx: 525, fy: 525, cx: 319.5, cy: 239.5}
  # A Kinect-class depth camera at the colour camera's optical frame (registered depth).
  range_sensor: {id: depth_camera, driver: sim_rgbd, kind: fixed_3d, frame_id: camera_optical,
                 width: 640, height: 480, fx: 525, fy: 525}
