designate_library(designate_robot_model
  SOURCES robot_model.cc urdf_parser.cc urdf_limits.cc kinematic_chain.cc transform_buffer.cc look_at.cc
          padded_shape.cc self_ray.cc
  PUBLIC_DEPS designate_geometry Eigen3::Eigen absl::status absl::statusor
  DEPS urdfdom::urdfdom_model console_bridge::console_bridge absl::strings)
