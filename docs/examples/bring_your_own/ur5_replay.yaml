# Bring your own robot, step 2: the same UR5, its camera and depth replaced by a recording:
# scene.pcd (an organised colour cloud) and scene.yaml (its camera_info), as written by
#   designate-cli --server HOST:PORT record --camera camera --sensor depth_camera -o scene.pcd
# against step 1, or by any RGB-D camera's driver. Run: designate-allinone --config ur5_replay.yaml
hardware_gateway:
  time_scale: 1
  robot:
    urdf_file: ur5.urdf
    arm_base_link: base_link
    arm_tip_link: tool0
    static_transforms:
      - {parent: world, child: base_link, xyz: [0.55, 0.0, 0.15]}
      - {parent: world, child: camera_link, xyz: [0.25, -0.55, 0.95], rpy: [0, 0.70, 0.653]}
      - {parent: camera_link, child: camera_optical, rpy: [-1.5707963, 0, -1.5707963]}
    ground: {point: [0, 0, 0], normal: [0, 0, 1]}
    initial_joint_state: {shoulder_lift_joint: -1.5708, wrist_1_joint: -1.5708}
  end_effector: {pitch_method: 2, pitch_value: 0.3, tip_link: tool0}
  arm: {id: arm, driver: sim}
  # The recording is both the camera (its colour) and the 3D sensor (its points), sharing stamps.
  cameras:
    - {id: camera, driver: recording, frame_id: camera_optical, recording: scene.pcd,
       camera_info_file: scene.yaml}
  range_sensor: {id: depth_camera, driver: recording, frame_id: camera_optical,
                 recording: scene.pcd, camera_info_file: scene.yaml}
