# A checkerboard for camera calibration (designate-cli calibrate). 9 x 6 inner corners, 4 cm squares.
name: calibration_board
ground: {height: 0.0, color: [110, 110, 105], checker_m: 0.0}
light: {direction: [0.0, 0.0, -1.0], ambient: 0.6}
objects:
  - {name: board, shape: checkerboard, rows: 7, cols: 10, square_m: 0.04, position: [1.5, 0.0, 0.5], rpy: [0, -1.2, 0], color: [255, 255, 255]}
