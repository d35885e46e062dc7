find_package(PCL REQUIRED COMPONENTS common io)
designate_test(perception_test
  SOURCES poi_estimate_test.cc voxel_map_test.cc self_filter_test.cc milk_cloud_test.cc
          frame_sensor_plan_test.cc
  DEPS designate_perception designate_hardware designate_hardware_drivers ${PCL_IO_LIBRARIES} yaml-cpp)
target_include_directories(perception_test PRIVATE ${PCL_INCLUDE_DIRS})
