# Benchmarks print tables; nothing here asserts on time. Run them from build/bin/.
designate_executable(planning_benchmark SOURCES planning_benchmark.cc
  DEPS designate_kinematics designate_test_support)
find_package(orocos_kdl CONFIG QUIET)
if(orocos_kdl_FOUND)
  # KDL is a benchmark-only dependency: our libraries never link it.
  designate_executable(ik_benchmark SOURCES ik_benchmark.cc kdl_chain.cc
    DEPS designate_kinematics designate_test_support)
  target_include_directories(ik_benchmark PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ik_benchmark PRIVATE ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "liborocos-kdl-dev not found: ik_benchmark is not built")
endif()
designate_executable(gateway_benchmark SOURCES gateway_benchmark.cc
  DEPS designate_hardware designate_hardware_drivers)
designate_executable(perception_accuracy SOURCES perception_accuracy.cc
  DEPS designate_perception designate_hardware designate_hardware_drivers)
find_package(PCL REQUIRED COMPONENTS common octree)
designate_executable(perception_speed SOURCES perception_speed.cc
  DEPS designate_perception designate_assets ${PCL_OCTREE_LIBRARIES})
target_include_directories(perception_speed PRIVATE ${PCL_INCLUDE_DIRS})
designate_library(designate_bench_stack
  SOURCES stack.cc
  PUBLIC_DEPS designate_proto designate_chassis
  DEPS designate_gateway_service designate_perception_service designate_kinematics_service
       designate_orchestrator_service designate_hardware_drivers)
designate_executable(designate_benchmark SOURCES designate_benchmark.cc
  DEPS designate_bench_stack designate_hardware designate_hardware_drivers designate_robot_model
       designate_camera designate_perception designate_wire)
# What crosses the radio link: the OCU's traffic through a counting TCP relay.
designate_executable(radio_benchmark SOURCES radio_benchmark.cc byte_relay.cc
  DEPS designate_bench_stack designate_hardware designate_hardware_drivers designate_wire)
designate_executable(device_benchmark SOURCES device_benchmark.cc
  DEPS designate_emulators designate_hardware designate_hardware_drivers designate_test_support)
