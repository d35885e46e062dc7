designate_library(designate_perception
  SOURCES poi_estimate.cc
  PUBLIC_DEPS designate_geometry Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings)
