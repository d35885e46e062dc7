designate_library(designate_geometry
  SOURCES rigid_transform.cc sensor_view.cc primitive_shape.cc planar_drive.cc
  PUBLIC_DEPS designate_common Eigen3::Eigen absl::status absl::statusor absl::strings)
