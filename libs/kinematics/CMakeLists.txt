designate_library(designate_kinematics
  SOURCES goal_pose.cc arm_kinematics.cc ik_solver.cc
  PUBLIC_DEPS designate_robot_model designate_geometry Eigen3::Eigen absl::status absl::statusor
  DEPS absl::strings)
