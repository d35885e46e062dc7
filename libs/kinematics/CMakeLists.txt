find_package(fcl CONFIG REQUIRED)
find_package(ompl CONFIG REQUIRED)

designate_library(designate_kinematics
  SOURCES goal_pose.cc arm_kinematics.cc subproblems.cc screw_chain.cc closed_form_families.cc
          closed_form_ik.cc ik_solver.cc voxel_blocks.cc
          collision_checker.cc path_planner.cc path_timing.cc via_memory.cc
  PUBLIC_DEPS designate_robot_model designate_geometry Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings absl::flat_hash_map fcl ${OMPL_LIBRARIES})
# OMPL and FCL headers stay inside the .cc files: nothing that includes our headers sees them.
target_include_directories(designate_kinematics PRIVATE ${OMPL_INCLUDE_DIRS})
