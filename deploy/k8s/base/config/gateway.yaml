# The hardware gateway on the built-in simulated rig, in real time. For a real robot, replace the
# hardware_gateway section with your drivers' (docs/hardware_gateway.md) and add the device files
# to the gateway's container in robot.yaml.
hardware_gateway:
  time_scale: 1
