# Bring your own robot (docs/bring_your_own_robot.md), step 1: a stock Panda URDF (panda.urdf
# beside this file) with a fixed RGB-D camera, in the simulated default scene. One file for every
# executable: the gateway reads its section, perception and kinematics take the robot from the
# gateway. Run: designate-allinone --config panda.yaml
server: {internal_listen: "127.0.0.1:50054"}  # the gateway, for designate-cli record
hardware_gateway:
  time_scale: 1                   # real time; 0 runs the simulated devices instantly.
  scene: objects_on_ground        # the built-in scene, in the frame `world` below.
  robot:
    urdf_file: panda.urdf         # relative paths resolve against this file's folder.
    arm_base_link: panda_link0
    arm_tip_link: panda_link8
    # Frames the URDF lacks, added as fixed links (no URDF edit): the robot placed in a world
    # frame (on a 15 cm riser), the camera on a tripod, and its optical frame (z forward).
    static_transforms:
      - {parent: world, child: panda_link0, xyz: [0.55, 0.0, 0.15]}
      - {parent: world, child: camera_link, xyz: [0.25, -0.55, 0.95], rpy: [0, 0.70, 0.653]}
      - {parent: camera_link, child: camera_optical, rpy: [-1.5707963, 0, -1.5707963]}
    ground: {point: [0, 0, 0], normal: [0, 0, 1]}                     # in `world`.
    initial_joint_state: {panda_joint2: -0.785, panda_joint4: -2.356, panda_joint6: 1.571, panda_joint7: 0.785}
  end_effector: {pitch_method: 1, pitch_value: 0.785, tip_link: panda_link8}
  arm: {id: arm, driver: sim}
  cameras:
    - {id: camera, driver: sim, frame_id: camera_optical, width: 640, height: 480,
       fx: 525, fy: 525, cx: 319.5, cy: 239.5}
  # A Kinect-class depth camera at the colour camera's optical frame (registered depth).
  range_sensor: {id: depth_camera, driver: sim_rgbd, kind: fixed_3d, frame_id: camera_optical,
                 width: 640, height: 480, fx: 525, fy: 525}
