designate_test(geometry_test
  SOURCES rigid_transform_test.cc planar_drive_test.cc check_test.cc primitive_shape_test.cc
  DEPS designate_geometry)
