# A bag on a low table in front of the rig. Poses are in base_link (see objects_on_ground.yaml).
name: bag_on_table
ground: {height: 0.0, color: [110, 110, 105], checker_m: 0.5}
light: {direction: [-0.2, 0.3, -1.0], ambient: 0.4}
objects:
  - {name: table_top, shape: box, size: [0.7, 0.9, 0.04], position: [1.15, 0.0, 0.38], color: [160, 120, 80]}
  - {name: table_leg_1, shape: box, size: [0.05, 0.05, 0.36], position: [0.85, 0.4, 0.18], color: [90, 70, 50]}
  - {name: table_leg_2, shape: box, size: [0.05, 0.05, 0.36], position: [0.85, -0.4, 0.18], color: [90, 70, 50]}
  - {name: table_leg_3, shape: box, size: [0.05, 0.05, 0.36], position: [1.45, 0.4, 0.18], color: [90, 70, 50]}
  - {name: table_leg_4, shape: box, size: [0.05, 0.05, 0.36], position: [1.45, -0.4, 0.18], color: [90, 70, 50]}
  - {name: bag, shape: box, size: [0.3, 0.4, 0.2], position: [1.1, 0.05, 0.5], rpy: [0, 0, 0.25], color: [30, 60, 35]}
  - {name: bag_handle, shape: capsule, radius: 0.015, length: 0.22, position: [1.1, 0.05, 0.615], rpy: [1.5708, 0, 0.25], color: [20, 20, 20]}
  - {name: bottle, shape: cylinder, radius: 0.035, length: 0.24, position: [1.3, -0.3, 0.52], color: [200, 200, 220]}
