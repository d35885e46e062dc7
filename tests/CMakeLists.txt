include(GoogleTest)

# ../shared beside the checkout holds the real robot descriptions and clouds tests read (never
# copied into the repository). DESIGNATE_SHARED_DIR in the environment overrides it at run time.
set(DESIGNATE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The project's shared/ folder")

function(designate_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} designate_test_support GTest::gtest_main GTest::gmock)
  designate_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

add_library(designate_test_support INTERFACE)
target_include_directories(designate_test_support INTERFACE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(designate_test_support INTERFACE
  DESIGNATE_SHARED_DIR="${DESIGNATE_SHARED_DIR}")

add_subdirectory(geometry)
add_subdirectory(config)
add_subdirectory(robot_model)
add_subdirectory(services)
add_subdirectory(orchestration)
add_subdirectory(kinematics)
add_subdirectory(camera)
add_subdirectory(perception)
add_subdirectory(hardware)
add_subdirectory(client)
add_subdirectory(deploy)
add_subdirectory(layout)
add_subdirectory(fuzz)
