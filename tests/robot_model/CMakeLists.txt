designate_test(robot_model_test
  SOURCES robot_model_test.cc urdf_parser_test.cc kinematic_chain_test.cc fk_property_test.cc
          transform_buffer_test.cc padded_shape_test.cc self_ray_test.cc
  DEPS designate_robot_model)
