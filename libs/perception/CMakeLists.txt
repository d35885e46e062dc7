designate_library(designate_perception
  SOURCES poi_estimate.cc voxel_map.cc cloud_batch.cc ray_cast.cc self_filter.cc scan_window.cc
  PUBLIC_DEPS designate_geometry designate_robot_model Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings absl::flat_hash_map absl::flat_hash_set)
# The map is our own hashed voxel grid (docs/perception.md "Map structure"); PCL's octree is the
# baseline beside it in benchmarks/perception_speed.cc.
