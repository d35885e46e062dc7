# Built-in rig variant lidar3d_mast: the 3D sensor is a 32-beam spinning lidar (+15 to -16 deg,
# 1 deg apart, 0.2 deg columns, 10 Hz: Hesai PandarXT-32 class) fixed on the mast's front, pitched
# 0.6 rad down so the ground in front of the cart is in its beams. One revolution per request.
range_sensor:
  id: lidar3d
  driver: sim_lidar3d
  kind: fixed_3d
  frame_id: mast_lidar3d_link
  beams: 32
  min_elevation_deg: -16
  max_elevation_deg: 15
  azimuth_step_deg: 0.2
  noise_sigma_m: 0.01
  rate_hz: 10
