find_package(PCL REQUIRED COMPONENTS common octree)

designate_library(designate_perception
  SOURCES poi_estimate.cc voxel_map.cc cloud_batch.cc ray_cast.cc self_filter.cc scan_window.cc
  PUBLIC_DEPS designate_geometry designate_robot_model Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings ${PCL_COMMON_LIBRARIES} ${PCL_OCTREE_LIBRARIES})
# PCL headers stay inside the .cc files.
target_include_directories(designate_perception PRIVATE ${PCL_INCLUDE_DIRS})
