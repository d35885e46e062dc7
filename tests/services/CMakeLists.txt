designate_test(services_test
  SOURCES server_test.cc kinematics_service_test.cc perception_service_test.cc chassis_test.cc
          gateway_service_test.cc perception_map_test.cc designate_test.cc sim_truth.cc
          perception_description_test.cc emulated_rig_test.cc audit_log_test.cc
          stream_limiter_test.cc approach_test.cc watch_test.cc stop_test.cc
  DEPS designate_emulators designate_gateway_service designate_perception_service designate_kinematics_service
       designate_orchestrator_service designate_client designate_hardware_drivers designate_wire)

# The bad-input suite: table-driven refusals across the four services (bad_input_cases.h). One
# ctest for the whole table, so the four services start once, not once per case.
add_executable(bad_input_test bad_input_test.cc)
target_link_libraries(bad_input_test PRIVATE designate_emulators designate_gateway_service
  designate_perception_service designate_kinematics_service designate_orchestrator_service
  designate_client designate_hardware_drivers designate_wire designate_test_support
  GTest::gtest_main GTest::gmock)
designate_warnings(bad_input_test)
add_test(NAME bad_input_test COMMAND bad_input_test)
set_tests_properties(bad_input_test PROPERTIES TIMEOUT 600)

# The system test's ground-truth checks: run by executables_test.sh against separate processes.
add_executable(system_test system_test.cc sim_truth.cc)
target_link_libraries(system_test PRIVATE designate_wire designate_hardware designate_robot_model
  designate_proto gRPC::grpc++ designate_test_support GTest::gtest_main GTest::gmock)
designate_warnings(system_test)

# System test: the real executables as separate processes, probed with designate-cli.
add_test(NAME executables_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/executables_test.sh" "${CMAKE_BINARY_DIR}/bin"
          "${DESIGNATE_SHARED_DIR}")
set_tests_properties(executables_test PROPERTIES TIMEOUT 600)

# Mutual TLS on every port, with certificates made by deploy/make-test-certs.sh.
add_test(NAME tls_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tls_test.sh" "${CMAKE_BINARY_DIR}/bin" "${PROJECT_SOURCE_DIR}/deploy")
set_tests_properties(tls_test PROPERTIES TIMEOUT 400)

# The dead-man: a client frozen by SIGSTOP mid-motion stops the arm within client_timeout_s.
add_test(NAME dead_man_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/dead_man_test.sh" "${CMAKE_BINARY_DIR}/bin")
set_tests_properties(dead_man_test PROPERTIES TIMEOUT 300)

# Bring your own robot (docs/bring_your_own_robot.md): the UR5 and the Panda of ../shared with
# the example configs, in the sim and on a recording of it.
add_test(NAME byo_robot_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/byo_robot_test.sh" "${CMAKE_BINARY_DIR}/bin"
          "${PROJECT_SOURCE_DIR}/docs/examples/bring_your_own" "${DESIGNATE_SHARED_DIR}")
set_tests_properties(byo_robot_test PROPERTIES TIMEOUT 400)
