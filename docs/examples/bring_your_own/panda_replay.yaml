# Bring your own robot, step 2: the same Panda, its camera and depth replaced by a recording:
# scene.pcd (an organised colour cloud) and scene.yaml (its camera_info), as written by
#   designate-cli --server HOST:PORT record --camera camera --sensor depth_camera -o scene.pcd
# against step 1, or by any RGB-D camera's driver. Run: designate-allinone --config panda_replay.yaml
hardware_gateway:
  time_scale: 1
  robot:
    urdf_file: panda.urdf
    arm_base_link: panda_link0
    arm_tip_link: panda_link8
    static_transforms:
      - {parent: world, child: panda_link0, xyz: [0.55, 0.0, 0.15]}
      - {parent: world, child: camera_link, xyz: [0.25, -0.55, 0.95], rpy: [0, 0.70, 0.653]}
      - {parent: camera_link, child: camera_optical, rpy: [-1.5707963, 0, -1.5707963]}
    ground: {point: [0, 0, 0], normal: [0, 0, 1]}
    initial_joint_state: {panda_joint2: -0.785, panda_joint4: -2.356, panda_joint6: 1.571, panda_joint7: 0.785}
  end_effector: {pitch_method: 1, pitch_value: 0.785, tip_link: panda_link8}
  arm: {id: arm, driver: sim}
  # The recording is both the camera (its colour) and the 3D sensor (its points), sharing stamps.
  cameras:
    - {id: camera, driver: recording, frame_id: camera_optical, recording: scene.pcd,
       camera_info_file: scene.yaml}
  range_sensor: {id: depth_camera, driver: recording, frame_id: camera_optical,
                 recording: scene.pcd, camera_info_file: scene.yaml}
