# The hardware gateway on the built-in simulated rig, in real time. For a real robot, replace the
# hardware_gateway section with your drivers' (docs/hardware_gateway.md).
hardware_gateway:
  time_scale: 1
