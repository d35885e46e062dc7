# Typed, checked reads of a YAML configuration node, with errors that name the key's path.
designate_library(designate_config
  SOURCES config_node.cc
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp absl::status absl::statusor
  DEPS absl::strings)
