#pragma once

// The RPCs requests_fuzz calls, in the order its input's first byte picks them, shared with the
// seed writer (request_seeds.cc) so the seeds always name the RPC they were written for.

#include <array>
#include <string_view>

namespace designate::testing {

inline constexpr std::array<std::string_view, 34> kFuzzedRpcs = {
    "Orchestrator.ListCameras",
    "Orchestrator.Stop",
    "Orchestrator.Resume",
    "Orchestrator.ListDesignations",
    "Orchestrator.GetDiagnostics",
    "Orchestrator.GetActivity",
    "HardwareGateway.GetRobotDescription",
    "HardwareGateway.ListCameras",
    "HardwareGateway.GetCameraInfo",
    "HardwareGateway.GetRobotState",
    "HardwareGateway.StreamRobotState",
    "HardwareGateway.Aim",
    "HardwareGateway.ExecuteTrajectory",
    "HardwareGateway.GetBaseState",
    "HardwareGateway.DriveBase",
    "HardwareGateway.DriveBaseVelocity",
    "HardwareGateway.Stop",
    "HardwareGateway.Resume",
    "HardwareGateway.GetDiagnostics",
    "Kinematics.LoadRobot",
    "Kinematics.GetWorkspace",
    "Kinematics.ComputeGoalPose",
    "Kinematics.SolveIk",
    "Kinematics.PlanPath",
    "Kinematics.CheckPath",
    "Perception.PixelToRay",
    "Perception.EstimatePoi",
    "Perception.PlanScan",
    "Perception.InsertCloud",
    "Perception.CastRay",
    "Perception.Refine",
    "Perception.ClearMap",
    "Perception.GetOccupiedVoxels",
    "Perception.GetMapInfo",
};

/// The RPC's place in kFuzzedRpcs, or -1.
inline int FuzzedRpcIndex(std::string_view rpc) {
  for (size_t i = 0; i < kFuzzedRpcs.size(); ++i) {
    if (kFuzzedRpcs[i] == rpc) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace designate::testing
