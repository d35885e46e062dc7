# The Designate pipeline as a pure library over three ports (devices, perception, kinematics);
# services/orchestrator implements the ports over gRPC.
designate_library(designate_orchestration
  SOURCES designation.cc designation_options.cc acquisition.cc arm_stages.cc approach_stage.cc
          refine_verdict.cc ports.cc arm_lease.cc write_failures.cc approach.cc lattice_route.cc
          reach_view.cc
  PUBLIC_DEPS designate_camera designate_robot_model designate_geometry Eigen3::Eigen absl::status
              absl::statusor absl::flat_hash_map absl::flat_hash_set
  DEPS absl::strings absl::str_format)
