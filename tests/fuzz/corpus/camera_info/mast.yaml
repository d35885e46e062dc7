image_width: 1280
image_height: 720
camera_name: mast_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [900, 0, 640, 0, 900, 360, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.01, -0.02, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [900, 0, 640, 0, 0, 900, 360, 0, 0, 0, 1, 0]
