# Built-in rig variant rgbd_ptu: the 3D sensor is an RGB-D camera on the pan-tilt unit (on top of
# the lidar), pointed at the estimate before each frame. Its colour image is the camera
# ptu_camera (same optical frame and intrinsics).
range_sensor:
  id: ptu_rgbd
  driver: sim_rgbd
  kind: pointed_3d
  frame_id: ptu_rgbd_optical_frame
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  rate_hz: 30
cameras:
  - {id: mast_camera, driver: sim, frame_id: mast_camera_optical_frame, width: 1280, height: 720,
     fx: 920.0, fy: 920.0, cx: 640.0, cy: 360.0, distortion: [-0.08, 0.03, 0.0, 0.0, 0.0], rate_hz: 10}
  - {id: ptu_camera, driver: sim, frame_id: ptu_rgbd_optical_frame, width: 640, height: 480,
     fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, rate_hz: 10}
  - {id: chassis_camera, driver: sim, frame_id: chassis_camera_optical_frame, width: 1280, height: 720,
     fx: 700.0, fy: 700.0, cx: 640.0, cy: 360.0, distortion: [-0.15, 0.05, 0.0, 0.0, 0.0], rate_hz: 10}
  - {id: wrist_camera, driver: sim, frame_id: wrist_camera_optical_frame, width: 640, height: 480,
     fx: 500.0, fy: 500.0, cx: 320.0, cy: 240.0, distortion: [0.0, 0.0, 0.0, 0.0, 0.0], rate_hz: 10}
