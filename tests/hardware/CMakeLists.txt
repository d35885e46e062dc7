designate_test(hardware_test
  SOURCES shapes_test.cc scene_test.cc lidar_test.cc renderer_test.cc rig_test.cc replay_test.cc
          calibration_test.cc depth_sensor_test.cc recording_test.cc organised_pcd_test.cc real_protocols_test.cc
          base_test.cc
  DEPS designate_hardware designate_hardware_drivers designate_organised_pcd)

# The real drivers against their emulators, in real time (loopback only).
designate_test(real_devices_test
  SOURCES real_devices_test.cc
  DEPS designate_hardware designate_hardware_drivers designate_emulators opencv_videoio opencv_imgproc)

# One suite per device interface, against the sim, replay and real (emulated) drivers.
designate_test(conformance_test
  SOURCES conformance_test.cc
  DEPS designate_hardware designate_hardware_drivers designate_emulators opencv_imgcodecs
       opencv_videoio)
