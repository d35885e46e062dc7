designate_test(camera_test
  SOURCES camera_model_test.cc
  DEPS designate_camera)
