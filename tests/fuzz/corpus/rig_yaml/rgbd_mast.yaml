# Built-in rig variant rgbd_mast: the 3D sensor is a fixed structured-light RGB-D camera
# (Kinect-class, 640x480 depth at 30 Hz) at the mast camera's optical frame, so the mast camera's
# colour image is registered to its depth. The PTU stays but carries nothing the pipeline uses.
range_sensor:
  id: depth_camera
  driver: sim_rgbd
  kind: fixed_3d
  frame_id: mast_camera_optical_frame
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  rate_hz: 30
