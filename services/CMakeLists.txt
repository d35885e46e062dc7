# Thin gRPC adapters over the pure libraries in libs/, and their executables.
add_subdirectory(chassis)
add_subdirectory(hardware_gateway)
add_subdirectory(perception)
add_subdirectory(kinematics)
add_subdirectory(orchestrator)
add_subdirectory(allinone)
