find_package(OpenCV REQUIRED COMPONENTS core calib3d)

designate_library(designate_perception
  SOURCES poi_estimate.cc camera_model.cc
  PUBLIC_DEPS designate_geometry Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings opencv_core opencv_calib3d)
# OpenCV headers stay inside the .cc files.
target_include_directories(designate_perception PRIVATE ${OpenCV_INCLUDE_DIRS})
