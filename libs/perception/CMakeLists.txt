find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(PCL REQUIRED COMPONENTS common octree)

designate_library(designate_perception
  SOURCES poi_estimate.cc camera_model.cc voxel_map.cc ray_cast.cc self_filter.cc scan_window.cc
  PUBLIC_DEPS designate_geometry designate_robot_model Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings opencv_core opencv_calib3d ${PCL_COMMON_LIBRARIES} ${PCL_OCTREE_LIBRARIES})
# OpenCV and PCL headers stay inside the .cc files.
target_include_directories(designate_perception PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
