time_scale: 0
scene: empty
arm: {id: arm, driver: replay}
cameras: [{id: c, driver: sim, width: -5}]
