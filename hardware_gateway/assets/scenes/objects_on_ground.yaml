# Objects on the ground in front of the rig (the default scene). Poses are in the rig's root
# frame (base_link: on the ground under the cart's centre, x forward, z up), metres and radians.
name: objects_on_ground
ground: {height: 0.0, color: [118, 112, 98], checker_m: 0.5}
light: {direction: [0.3, 0.2, -1.0], ambient: 0.4}
objects:
  - {name: red_box, shape: box, size: [0.22, 0.16, 0.12], position: [1.05, 0.35, 0.06], rpy: [0, 0, 0.4], color: [200, 35, 30]}
  - {name: pipe, shape: cylinder, radius: 0.04, length: 0.32, position: [1.1, -0.3, 0.04], rpy: [1.5708, 0, 0.7], color: [40, 80, 200]}
  - {name: ball, shape: sphere, radius: 0.09, position: [1.45, 0.0, 0.09], color: [40, 170, 60]}
  - {name: canister, shape: capsule, radius: 0.06, length: 0.2, position: [1.6, 0.55, 0.06], rpy: [1.5708, 0, 0.0], color: [230, 190, 30]}
  - {name: crate, shape: box, size: [0.4, 0.3, 0.3], position: [2.3, -0.5, 0.15], rpy: [0, 0, -0.2], color: [150, 100, 60]}
