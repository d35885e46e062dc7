# Pure C++ libraries, one per capability. None of them may link gRPC or protobuf: the dependency
# rule (docs/architecture.md) is enforced by what each target links, and tests/layout/layout_test.sh
# checks what each file includes.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(config)
add_subdirectory(camera)
add_subdirectory(robot_model)
add_subdirectory(kinematics)
add_subdirectory(perception)
add_subdirectory(orchestration)
