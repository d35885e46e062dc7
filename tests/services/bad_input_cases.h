#pragma once

// The cases of bad_input_test.cc: one row per request, in protobuf text format, against the
// default simulated rig (cameras mast_camera, chassis_camera, wrist_camera; arm joints
// arm_joint_1..6; pan-tilt ptu_pan, ptu_tilt; sensor lidar).

#include <grpcpp/support/status.h>

#include <ostream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"

namespace designate::testing {

struct BadInput {
  const char* name;
  std::string rpc;      // "Service.Method".
  std::string request;  // text format; InsertCloud's chunks are separated by "---".
  grpc::StatusCode code;
  std::string names;    // a substring the message must hold: the field or the value.
  bool logged = false;  // a Designate refused inside the pipeline is still in the audit log.
};

inline void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

inline std::string ArmState(const std::string& positions,
                            const std::string& extra = "") {  // six space-separated values.
  std::string text;
  std::string rest = positions;
  for (int i = 1; i <= 6; ++i) absl::StrAppend(&text, "name: 'arm_joint_", i, "' ");
  for (size_t at = 0; !rest.empty();) {
    at = rest.find(' ');
    absl::StrAppend(&text, "position: ", rest.substr(0, at), " ");
    rest = at == std::string::npos ? "" : rest.substr(at + 1);
  }
  return text + extra;
}

inline std::string Trajectory(const std::string& points) {
  std::string text;
  for (int i = 1; i <= 6; ++i) absl::StrAppend(&text, "joint_names: 'arm_joint_", i, "' ");
  return text + points;
}

inline std::string Point6(const std::string& positions, int64_t t_ns) {
  std::string text = "points { ";
  std::string rest = positions;
  for (size_t at = 0; !rest.empty();) {
    at = rest.find(' ');
    absl::StrAppend(&text, "positions: ", rest.substr(0, at), " ");
    rest = at == std::string::npos ? "" : rest.substr(at + 1);
  }
  return absl::StrCat(text, "time_from_start_ns: ", t_ns, " } ");
}

inline std::string Cloud(const std::string& layout_extra, const std::string& data) {
  return absl::StrCat(
      "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 12 row_step: 12 "
      "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
      "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
      "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } ",
      layout_extra, " } data: '", data, "'");
}

inline std::vector<BadInput> BadInputCases() {
  using C = grpc::StatusCode;
  const C kInvalid = C::INVALID_ARGUMENT, kNotFound = C::NOT_FOUND,
          kExhausted = C::RESOURCE_EXHAUSTED, kRange = C::OUT_OF_RANGE;
  const std::string huge(2000, 'x');
  const std::string home = "-2.4 1.2 2.3 0 -1.5 0";
  const std::string ray_ok = "origin {x: 0 y: 0 z: 1} direction {x: 1 y: 0 z: 0}";
  const std::string pose_ok = "position {x: 0.4 y: 0 z: 0.3} orientation {w: 1}";
  const std::string twelve_zero_bytes = R"(\000\000\000\000\000\000\000\000\000\000\000\000)";
  std::vector<BadInput> cases = {
      // ---- Orchestrator ----
      {"OrchDesignateUnknownCamera", "Orchestrator.Designate",
       "camera_id: 'nose' pixel {u: 1 v: 1}", kNotFound, "nose", true},
      {"OrchDesignatePixelOutside", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 5000 v: 10}", kInvalid, "5000", true},
      {"OrchDesignatePixelNegative", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 10 v: -3}", kInvalid, "-3", true},
      {"OrchDesignatePixelNan", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: nan v: 10}", kInvalid, "nan", true},
      {"OrchDesignatePixelInf", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 10 v: inf}", kInvalid, "inf", true},
      {"OrchDesignatePixelHuge", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 1e300 v: 1e300}", kInvalid, "1e+300", true},
      {"OrchDesignateStandoffNegative", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} standoff_m: -0.1", kInvalid, "standoff_m",
       true},
      {"OrchDesignateStandoffNan", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} standoff_m: nan", kInvalid, "standoff_m",
       true},
      {"OrchDesignateStandoffHuge", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} standoff_m: 1e9", kInvalid, "standoff_m",
       true},
      {"OrchDesignateStampInTheFuture", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} frame_stamp_ns: 9223372036854775807", kRange,
       "frame_stamp_ns", true},
      {"OrchDesignateStampNegative", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} frame_stamp_ns: -5", kInvalid,
       "frame_stamp_ns", true},
      {"OrchDesignateClientIdLong", "Orchestrator.Designate",
       "camera_id: 'mast_camera' pixel {u: 640 v: 500} client_id: '" + huge + "'", kInvalid,
       "client_id is 2000 bytes long, over the limit of 128"},
      {"OrchDesignateClientIdControl", "Orchestrator.Designate",
       R"(camera_id: 'mast_camera' pixel {u: 640 v: 500} client_id: 'ocu\nFAKE LOG LINE')",
       kInvalid, "client_id holds a control character"},
      {"OrchDesignateCameraIdLong", "Orchestrator.Designate",
       "camera_id: '" + huge + "' pixel {u: 640 v: 500}", kInvalid, "camera_id is 2000 bytes"},
      {"OrchListLimitHuge", "Orchestrator.ListDesignations", "limit: 4294967295", kInvalid,
       "limit 4294967295 is over the limit of 1000"},
      {"OrchListClientIdLong", "Orchestrator.ListDesignations", "client_id: '" + huge + "'",
       kInvalid, "client_id is 2000 bytes"},
      {"OrchGetFrameUnknownCamera", "Orchestrator.GetFrame", "camera_id: 'nose'", kNotFound,
       "nose"},
      {"OrchStreamFramesUnknownCamera", "Orchestrator.StreamFrames", "camera_id: 'nose'", kNotFound,
       "nose"},
      {"OrchStreamFramesNegativeRate", "Orchestrator.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: -1", kInvalid, "max_rate_hz"},
      {"OrchStreamFramesNanRate", "Orchestrator.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: nan", kInvalid, "max_rate_hz"},
      {"OrchStreamFramesInfRate", "Orchestrator.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: -inf", kInvalid, "max_rate_hz"},
      {"OrchStreamFramesTinyRate", "Orchestrator.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: 1e-300", kInvalid, "at least 0.001, got 1e-300"},
      {"OrchReachViewUnknownCamera", "Orchestrator.GetReachView", "camera_id: 'nose'", kNotFound,
       "nose"},
      {"OrchReachViewColumnsHuge", "Orchestrator.GetReachView", "columns: 4294967295", kInvalid,
       "columns 4294967295"},
      {"OrchReachViewRowsOver", "Orchestrator.GetReachView", "rows: 121", kInvalid, "rows 121"},
      {"OrchReachViewStandoffNegative", "Orchestrator.GetReachView", "standoff_m: -0.5", kInvalid,
       "standoff_m"},
      {"OrchReachViewStandoffNan", "Orchestrator.GetReachView", "standoff_m: nan", kInvalid,
       "standoff_m"},
      {"OrchReachViewStandoffHuge", "Orchestrator.GetReachView", "standoff_m: 1e300", kInvalid,
       "standoff_m"},
      {"OrchReachViewCameraIdLong", "Orchestrator.GetReachView", "camera_id: '" + huge + "'",
       kInvalid, "camera_id is 2000 bytes"},
      {"OrchWatchClientIdLong", "Orchestrator.WatchDesignations", "client_id: '" + huge + "'",
       kInvalid, "client_id is 2000 bytes"},
      {"OrchWatchClientIdControl", "Orchestrator.WatchDesignations", R"(client_id: 'ocu\nFAKE')",
       kInvalid, "client_id holds a control character"},

      // ---- HardwareGateway ----
      {"GwCameraInfoUnknown", "HardwareGateway.GetCameraInfo", "camera_id: 'nose'", kNotFound,
       "nose"},
      {"GwGetFrameUnknown", "HardwareGateway.GetFrame", "camera_id: 'nose'", kNotFound, "nose"},
      {"GwGetFrameIdLong", "HardwareGateway.GetFrame", "camera_id: '" + huge + "'", kNotFound,
       "unknown camera"},
      {"GwStreamFramesUnknown", "HardwareGateway.StreamFrames", "camera_id: 'nose'", kNotFound,
       "nose"},
      {"GwStreamFramesNegativeRate", "HardwareGateway.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: -2", kInvalid, "max_rate_hz"},
      {"GwStreamFramesInfRate", "HardwareGateway.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: inf", kInvalid, "max_rate_hz"},
      {"GwStreamFramesTinyRate", "HardwareGateway.StreamFrames",
       "camera_id: 'mast_camera' max_rate_hz: 0.0001", kInvalid, "got 0.0001"},
      {"GwRobotStateNegativeStamp", "HardwareGateway.GetRobotState", "stamp_ns: -1", kInvalid,
       "stamp_ns must be >= 0"},
      {"GwRobotStateFutureStamp", "HardwareGateway.GetRobotState", "stamp_ns: 9223372036854775807",
       kRange, "9223372036854775807"},
      {"GwRobotStateAncientStamp", "HardwareGateway.GetRobotState", "stamp_ns: 1", kRange,
       "stamp_ns 1"},
      {"GwStreamStateNegativeRate", "HardwareGateway.StreamRobotState", "rate_hz: -30", kInvalid,
       "rate_hz"},
      {"GwStreamStateNanRate", "HardwareGateway.StreamRobotState", "rate_hz: nan", kInvalid,
       "rate_hz"},
      {"GwStreamStateHugeRate", "HardwareGateway.StreamRobotState", "rate_hz: 1e9", kInvalid,
       "rate_hz"},
      {"GwAimPanNan", "HardwareGateway.Aim", "angles {pan: nan tilt: 0.3}", kInvalid, "pan"},
      {"GwAimTiltInf", "HardwareGateway.Aim", "angles {pan: 0 tilt: -inf}", kInvalid, "tilt"},
      {"GwAimPanBeyondLimit", "HardwareGateway.Aim", "angles {pan: 100 tilt: 0.3}", kInvalid,
       "100"},
      {"GwAimTiltBeyondLimit", "HardwareGateway.Aim", "angles {pan: 0 tilt: -7}", kInvalid, "-7"},
      {"GwAimLookAtNan", "HardwareGateway.Aim", "look_at {point {x: nan y: 0 z: 0}}", kInvalid,
       "look_at"},
      {"GwAimLookAtHuge", "HardwareGateway.Aim", "look_at {point {x: 1e300 y: 1e300 z: 0}}",
       kInvalid, "look_at"},
      {"GwAimLookAtUnknownFrame", "HardwareGateway.Aim",
       "look_at {header {frame_id: 'moon'} point {x: 1 y: 0 z: 0}}", kNotFound, "moon"},
      {"GwScanRangeNegative", "HardwareGateway.Scan", "tilt_center: 0.4 tilt_range: -0.2", kInvalid,
       "tilt_range"},
      {"GwScanRangeNan", "HardwareGateway.Scan", "tilt_center: 0.4 tilt_range: nan", kInvalid,
       "tilt_range"},
      {"GwScanCenterInf", "HardwareGateway.Scan", "tilt_center: inf tilt_range: 0.2", kInvalid,
       "tilt_center"},
      {"GwScanPanNan", "HardwareGateway.Scan", "tilt_center: 0.4 tilt_range: 0.2 pan: nan",
       kInvalid, "pan"},
      {"GwScanWindowBeyondLimits", "HardwareGateway.Scan", "tilt_center: 40 tilt_range: 0.2",
       kInvalid, "tilt"},
      {"GwScanLookAtExtentNegative", "HardwareGateway.Scan",
       "use_look_at: true look_at {point {x: 2 y: 0 z: 0}} extent_m: -1", kInvalid, "extent_m"},
      {"GwScanLookAtNan", "HardwareGateway.Scan", "use_look_at: true look_at {point {x: nan}}",
       kInvalid, "look_at"},
      {"GwScanNotBeforeFarAhead", "HardwareGateway.Scan",
       "tilt_center: 0.4 tilt_range: 0.2 not_before_ns: 9000000000000000000", kInvalid,
       "not_before_ns"},
      {"GwStreamScanUnknownSensor", "HardwareGateway.StreamScan", "sensor_id: 'sonar'", kNotFound,
       "sonar"},
      {"GwStreamScanNegativeRate", "HardwareGateway.StreamScan", "rate_hz: -1", kInvalid,
       "rate_hz"},
      {"GwDriveBaseNan", "HardwareGateway.DriveBase", "goal { x: nan }", kInvalid, "nan"},
      {"GwDriveBaseTooFar", "HardwareGateway.DriveBase", "goal { x: 500 y: 20 }", kInvalid,
       "over the limit of 20 m"},
      {"GwDriveBaseHuge", "HardwareGateway.DriveBase", "goal { x: 1e300 y: 1e300 }", kInvalid,
       "1e+300"},
      {"GwDriveBaseInfiniteYaw", "HardwareGateway.DriveBase", "goal { yaw: inf }", kInvalid, "inf"},
      {"GwDriveBaseHugeYaw", "HardwareGateway.DriveBase", "goal { yaw: 1e300 }", kInvalid,
       "goal.yaw"},
      {"GwDriveVelocityTooFast", "HardwareGateway.DriveBaseVelocity", "forward_mps: 2", kInvalid,
       "forward_mps 2"},
      {"GwDriveVelocityNan", "HardwareGateway.DriveBaseVelocity", "yaw_rate_rps: nan", kInvalid,
       "yaw_rate_rps nan"},
      {"GwDriveVelocityNegativeDuration", "HardwareGateway.DriveBaseVelocity",
       "forward_mps: 0.1 duration_s: -1", kInvalid, "duration_s"},
      {"GwExecuteEmpty", "HardwareGateway.ExecuteTrajectory", "", kInvalid, "trajectory"},
      {"GwExecuteUnknownJoint", "HardwareGateway.ExecuteTrajectory",
       "trajectory { joint_names: 'elbow' points { positions: 0 time_from_start_ns: 1000000 } }",
       kInvalid, "elbow"},
      {"GwExecuteWrongCount", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6("0 0 0", 1'000'000)) + "}", kInvalid, "positions"},
      {"GwExecuteNanVelocity", "HardwareGateway.ExecuteTrajectory",
       "trajectory { joint_names: 'arm_joint_1' points { positions: -0.1 velocities: nan "
       "time_from_start_ns: 1000000000 } }",
       kInvalid, "velocities[0]"},
      {"GwExecuteNan", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6("-2.4 1.2 nan 0 -1.5 0", 1'000'000'000)) + "}", kInvalid,
       "nan"},
      {"GwExecuteBeyondLimits", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6("-2.4 9 2.3 0 -1.5 0", 1'000'000'000)) + "}", kInvalid,
       "arm_joint_2"},
      {"GwExecuteTimesDecrease", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " +
           Trajectory(Point6(home, 2'000'000'000) +
                      Point6("-2.4 1.2 2.2 0 -1.5 0", 1'000'000'000)) +
           "}",
       kInvalid, "time_from_start"},
      {"GwExecuteNegativeTime", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6(home, -1'000'000'000)) + "}", kInvalid,
       "time_from_start"},
      {"GwExecuteTooFast", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6("0 0 0 0 0 0", 1)) + "}", kInvalid, "velocity"},
      {"GwExecuteDuplicateJoint", "HardwareGateway.ExecuteTrajectory",
       "trajectory { joint_names: 'arm_joint_1' joint_names: 'arm_joint_1' "
       "points { positions: -2.4 positions: -2.4 time_from_start_ns: 1000000000 } }",
       kInvalid, "arm_joint_1"},
      {"GwExecutePtuJoint", "HardwareGateway.ExecuteTrajectory",
       "trajectory { joint_names: 'ptu_pan' points { positions: 0 time_from_start_ns: 1000000000 } "
       "}",
       kInvalid, "ptu_pan"},
      {"GwExecuteVelocityCount", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " +
           Trajectory(
               "points { positions: -2.4 positions: 1.2 positions: 2.3 positions: 0 "
               "positions: -1.5 positions: 0 velocities: 1 time_from_start_ns: 1000000000 }") +
           "}",
       kInvalid, "velocities"},

      // ---- Perception ----
      {"PercPixelToRayNoCamera", "Perception.PixelToRay", "pixel {u: 1 v: 1}", kInvalid, "camera"},
      {"PercPixelToRayUnknownCamera", "Perception.PixelToRay", "camera_id: 'nose' pixel {u: 1}",
       kNotFound, "nose"},
      {"PercPixelToRayNan", "Perception.PixelToRay", "camera_id: 'mast_camera' pixel {u: nan}",
       kInvalid, "nan"},
      {"PercPixelToRayOutside", "Perception.PixelToRay",
       "camera_id: 'mast_camera' pixel {u: 1281 v: 1}", kInvalid, "1281"},
      {"PercPixelToRayZeroFocal", "Perception.PixelToRay",
       "camera_info {width: 640 height: 480 k: [0,0,320, 0,0,240, 0,0,1]} pixel {u: 1 v: 1}",
       kInvalid, "fx 0"},
      {"PercPixelToRayShortK", "Perception.PixelToRay",
       "camera_info {width: 640 height: 480 k: [500, 0, 320]} pixel {u: 1 v: 1}", kInvalid, "k"},
      {"PercPixelToRayZeroSize", "Perception.PixelToRay",
       "camera_info {width: 0 height: 480 k: [500,0,320, 0,500,240, 0,0,1]} pixel {u: 1 v: 1}",
       kInvalid, "0x480"},
      {"PercPixelToRayHugeSize", "Perception.PixelToRay",
       "camera_info {width: 4294967295 height: 4294967295 k: [500,0,320, 0,500,240, 0,0,1]} "
       "pixel {u: 1 v: 1}",
       kInvalid, "4294967295x4294967295"},
      {"PercPixelToRayUnknownDistortion", "Perception.PixelToRay",
       "camera_info {width: 640 height: 480 distortion_model: 'fisheye9' d: [1] "
       "k: [500,0,320, 0,500,240, 0,0,1]} pixel {u: 1 v: 1}",
       kInvalid, "fisheye9"},
      {"PercPixelToRayNanK", "Perception.PixelToRay",
       "camera_info {width: 640 height: 480 k: [nan,0,320, 0,500,240, 0,0,1]} pixel {u: 1 v: 1}",
       kInvalid, "nan"},
      {"PercPixelToRayBadPose", "Perception.PixelToRay",
       "camera_id: 'mast_camera' pixel {u: 1 v: 1} X_target_camera {transform {rotation {x: 3}}}",
       kInvalid, "X_target_camera"},
      {"PercEstimateZeroDirection", "Perception.EstimatePoi",
       "ray {origin {z: 1}} workspace {radius: 1} ground_normal {z: 1}", kInvalid, "direction"},
      {"PercEstimateNanOrigin", "Perception.EstimatePoi",
       "ray {origin {x: nan} direction {x: 1}} workspace {radius: 1} ground_normal {z: 1}",
       kInvalid, "origin"},
      {"PercEstimateHugeOrigin", "Perception.EstimatePoi",
       "ray {origin {x: 1e300 y: 1e300} direction {x: 1}} workspace {radius: 1} ground_normal {z: "
       "1}",
       kInvalid, "origin"},
      {"PercEstimateHugeDirection", "Perception.EstimatePoi",
       "ray {origin {z: 1} direction {x: 1e300 y: 1e300}} workspace {radius: 1} ground_normal {z: "
       "1}",
       kInvalid, "direction"},
      {"PercEstimateNegativeRadius", "Perception.EstimatePoi",
       "ray {" + ray_ok + "} workspace {radius: -1} ground_normal {z: 1}", kInvalid, "radius"},
      {"PercEstimateNanRadius", "Perception.EstimatePoi",
       "ray {" + ray_ok + "} workspace {radius: nan} ground_normal {z: 1}", kInvalid, "radius"},
      {"PercEstimateZeroNormal", "Perception.EstimatePoi",
       "ray {" + ray_ok + "} workspace {radius: 1}", kInvalid, "ground normal"},
      {"PercEstimateNanGround", "Perception.EstimatePoi",
       "ray {" + ray_ok + "} workspace {radius: 1} ground_point {z: nan} ground_normal {z: 1}",
       kInvalid, "ground_point"},
      {"PercPlanScanNanMargin", "Perception.PlanScan",
       "ray {" + ray_ok +
           "} estimate {segment_valid: true segment_near_m: 1 segment_far_m: 2} "
           "margin_m: nan",
       kInvalid, "margin_m"},
      {"PercPlanScanNegativeMargin", "Perception.PlanScan",
       "ray {" + ray_ok +
           "} estimate {segment_valid: true segment_near_m: 1 segment_far_m: 2} "
           "margin_m: -1",
       kInvalid, "margin_m"},
      {"PercPlanScanSegmentReversed", "Perception.PlanScan",
       "ray {" + ray_ok + "} estimate {segment_valid: true segment_near_m: 3 segment_far_m: 2}",
       kInvalid, "segment"},
      {"PercPlanScanSegmentNan", "Perception.PlanScan",
       "ray {" + ray_ok + "} estimate {segment_valid: true segment_near_m: nan segment_far_m: 2}",
       kInvalid, "segment"},
      {"PercPlanScanUnknownFrame", "Perception.PlanScan",
       "ray {header {frame_id: 'moon'} " + ray_ok +
           "} estimate {segment_valid: true segment_near_m: 1 segment_far_m: 2}",
       kNotFound, "moon"},
      {"PercPlanScanUnknownPtuJoint", "Perception.PlanScan",
       "ray {" + ray_ok +
           "} estimate {segment_valid: true segment_near_m: 1 segment_far_m: 2} "
           "ptu_joint_names: 'a' ptu_joint_names: 'b'",
       kNotFound, "'a'"},
      {"PercPlanScanJointNan", "Perception.PlanScan",
       "ray {" + ray_ok +
           "} estimate {segment_valid: true segment_near_m: 1 segment_far_m: 2} "
           "joint_state {name: 'ptu_pan' position: nan}",
       kInvalid, "ptu_pan"},
      {"PercCastZeroDirection", "Perception.CastRay", "ray {origin {z: 1}}", kInvalid, "direction"},
      {"PercCastNanOrigin", "Perception.CastRay", "ray {origin {x: nan} direction {x: 1}}",
       kInvalid, "origin"},
      {"PercCastHugeOrigin", "Perception.CastRay",
       "ray {origin {x: 1e300 y: 1e300 z: 1e300} direction {x: 1}}", kInvalid, "origin"},
      {"PercCastTinyResolution", "Perception.CastRay", "ray {" + ray_ok + "} resolution_m: 1e-9",
       kInvalid, "resolution_m"},
      {"PercCastNegativeResolution", "Perception.CastRay", "ray {" + ray_ok + "} resolution_m: -1",
       kInvalid, "resolution_m"},
      {"PercCastNanResolution", "Perception.CastRay", "ray {" + ray_ok + "} resolution_m: nan",
       kInvalid, "resolution_m"},
      {"PercCastHugeResolution", "Perception.CastRay", "ray {" + ray_ok + "} resolution_m: 1e300",
       kInvalid, "resolution_m"},
      {"PercCastHugeMinPoints", "Perception.CastRay", "ray {" + ray_ok + "} min_points: 4294967295",
       kInvalid, "min_points"},
      {"PercCastUnknownMode", "Perception.CastRay", "ray {" + ray_ok + "} mode: 7", kInvalid,
       "mode"},
      {"PercCastOtherFrame", "Perception.CastRay", "ray {header {frame_id: 'moon'} " + ray_ok + "}",
       kNotFound, "moon"},
      {"PercRefineNoPose", "Perception.Refine", "camera_id: 'mast_camera' pixel {u: 1 v: 1}",
       kInvalid, "X_map_camera"},
      {"PercRefineBadQuaternion", "Perception.Refine",
       "camera_id: 'mast_camera' pixel {u: 1 v: 1} X_map_camera {transform {rotation {x: 2 w: 2}}}",
       kInvalid, "X_map_camera"},
      {"PercRefineUnknownCamera", "Perception.Refine",
       "camera_id: 'nose' pixel {u: 1 v: 1} X_map_camera {transform {rotation {w: 1}}}", kNotFound,
       "nose"},
      {"PercRefineHugeMinPoints", "Perception.Refine",
       "camera_id: 'mast_camera' pixel {u: 1 v: 1} X_map_camera {transform {rotation {w: 1}}} "
       "min_points: 4294967295",
       kInvalid, "min_points"},
      {"PercVoxelsHugeMinPoints", "Perception.GetOccupiedVoxels", "min_points: 4294967295",
       kInvalid, "min_points"},
      {"PercVoxelsNegativeWithin", "Perception.GetOccupiedVoxels", "within {radius: -0.5}",
       kInvalid, "within.radius"},
      {"PercVoxelsInfiniteWithin", "Perception.GetOccupiedVoxels", "within {radius: inf}", kInvalid,
       "within.radius"},
      {"PercVoxelsNanWithinCenter", "Perception.GetOccupiedVoxels",
       "within {center {x: nan} radius: 1}", kInvalid, "within.center"},
      {"PercInsertNoLayout", "Perception.InsertCloud", "data: 'abc'", kInvalid, "layout"},
      {"PercInsertNoFields", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 12 row_step: 12 "
       "}",
       kInvalid, "x"},
      {"PercInsertUnknownFrame", "Perception.InsertCloud",
       "layout { header { frame_id: 'moon' } height: 1 width: 1 point_step: 12 row_step: 12 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } } data: '" +
           twelve_zero_bytes + "'",
       kNotFound, "moon"},
      {"PercInsertFieldPastPoint", "Perception.InsertCloud",
       Cloud("fields { name: 'intensity' offset: 4294967290 datatype: FLOAT32 count: 1 }",
             twelve_zero_bytes),
       kInvalid, "intensity"},
      {"PercInsertPointStepZero", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 0 row_step: 0 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } }",
       kInvalid, "point_step"},
      {"PercInsertPartialPoint", "Perception.InsertCloud", Cloud("", R"(\000\000\000)"), kInvalid,
       "12"},
      {"PercInsertHugeWidth", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 4294967295 width: 4294967295 "
       "point_step: 12 row_step: 4294967295 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } }",
       kInvalid, "row_step"},
      {"PercInsertRowStepShort", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 2 width: 2 point_step: 12 row_step: 12 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } }",
       kInvalid, "row_step"},
      {"PercInsertXAsInt8", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 3 row_step: 3 "
       "fields { name: 'x' offset: 0 datatype: INT8 count: 1 } "
       "fields { name: 'y' offset: 1 datatype: INT8 count: 1 } "
       "fields { name: 'z' offset: 2 datatype: INT8 count: 1 } }",
       kInvalid, "x"},
      {"PercInsertFieldTwice", "Perception.InsertCloud",
       Cloud("fields { name: 'z' offset: 0 datatype: FLOAT32 count: 1 }", twelve_zero_bytes),
       kInvalid, "field 'z' is named twice"},
      {"PercInsertXAsVector", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 12 row_step: 12 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 3 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } } data: '" +
           twelve_zero_bytes + "'",
       kInvalid, "count 3"},
      {"PercInsertPartialPaddedRow", "Perception.InsertCloud",
       "layout { header { frame_id: 'lidar_link' } height: 1 width: 1 point_step: 12 row_step: 16 "
       "fields { name: 'x' offset: 0 datatype: FLOAT32 count: 1 } "
       "fields { name: 'y' offset: 4 datatype: FLOAT32 count: 1 } "
       "fields { name: 'z' offset: 8 datatype: FLOAT32 count: 1 } } data: '" +
           twelve_zero_bytes + "'",
       kInvalid, "whole rows of 16"},
      {"PercInsertUnknownDatatype", "Perception.InsertCloud",
       Cloud("fields { name: 'w' offset: 0 datatype: 42 count: 1 }", twelve_zero_bytes), kInvalid,
       "42"},
      {"PercInsertBadSensorPose", "Perception.InsertCloud",
       Cloud("", twelve_zero_bytes) + " sensor_pose { transform { rotation { x: 5 } } }", kInvalid,
       "sensor_pose"},
      {"PercInsertJointNan", "Perception.InsertCloud",
       Cloud("", twelve_zero_bytes) + " joint_state { name: 'ptu_tilt' position: nan }", kInvalid,
       "ptu_tilt"},
      {"PercInsertLayoutTwice", "Perception.InsertCloud",
       Cloud("", twelve_zero_bytes) + "---" + Cloud("", twelve_zero_bytes), kInvalid, "layout"},

      // ---- Kinematics ----
      {"KinLoadNotXml", "Kinematics.LoadRobot", "urdf: '<robot' tip_link: 'x'", kInvalid,
       "not well-formed XML"},
      {"KinLoadNoTip", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/></robot>'", kInvalid, "tip_link"},
      {"KinLoadUnknownTip", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/></robot>' tip_link: 'hand'", kInvalid, "hand"},
      {"KinLoadDeep", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\">" +
           [] {
             std::string s;
             for (int i = 0; i < 5000; ++i) s += "<x>";
             return s;
           }() +
           "' tip_link: 'a'",
       kExhausted, "element nesting depth"},
      {"KinLoadManyLinks", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\">" +
           [] {
             std::string s;
             for (int i = 0; i < 1001; ++i) s += absl::StrCat("<link name=\"l", i, "\"/>");
             return s;
           }() +
           "</robot>' tip_link: 'l1'",
       kExhausted, "link count 1001"},
      {"KinLoadUnknownIgnoredLink", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>' "
       "tip_link: 'b' ignored_collision_pairs {link_a: 'a' link_b: 'ghost'}",
       kInvalid, "ghost"},
      {"KinLoadBadPitchMethod", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>' "
       "tip_link: 'b' end_effector {pitch_method: 9}",
       kInvalid, "pitch_method"},
      {"KinLoadNanToolOffset", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>' "
       "tip_link: 'b' end_effector {tool_offset {translation {x: nan}}}",
       kInvalid, "tool_offset"},
      {"KinLoadHugeLimits", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"-1e308\" "
       "upper=\"1e308\" effort=\"1\" velocity=\"1\"/></joint></robot>' tip_link: 'b'",
       kInvalid, "'j'"},
      {"KinLoadReversedLimits", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"1\" "
       "upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint></robot>' tip_link: 'b'",
       kInvalid, "'j'"},
      {"KinLoadZeroAxis", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/>"
       "</joint></robot>' tip_link: 'b'",
       kInvalid, "'j'"},
      {"KinLoadHugeOrigin", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1e300 1e300 0\"/>"
       "</joint></robot>' tip_link: 'b'",
       kInvalid, "'j'"},
      {"KinLoadNegativeBox", "Kinematics.LoadRobot",
       "urdf: '<robot name=\"r\"><link name=\"a\"/><link name=\"b\"><collision><geometry>"
       "<box size=\"-1 1 1\"/></geometry></collision></link><joint name=\"j\" "
       "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>' tip_link: 'b'",
       kInvalid, "'b'"},
      {"KinGoalNanPoi", "Kinematics.ComputeGoalPose", "poi {x: nan}", kInvalid, "poi"},
      {"KinGoalHugePoi", "Kinematics.ComputeGoalPose", "poi {x: 1e300 y: 1e300}", kInvalid, "poi"},
      {"KinGoalNegativeStandoff", "Kinematics.ComputeGoalPose", "poi {x: 0.5} standoff_m: -1",
       kInvalid, "standoff_m"},
      {"KinGoalNanOffset", "Kinematics.ComputeGoalPose", "poi {x: 0.5} vertical_offset_m: nan",
       kInvalid, "vertical_offset_m"},
      {"KinGoalHugeOffset", "Kinematics.ComputeGoalPose", "poi {x: 0.5} vertical_offset_m: 1e300",
       kInvalid, "vertical_offset_m"},
      {"KinGoalHugeStandoff", "Kinematics.ComputeGoalPose", "poi {x: 0.5} standoff_m: 1e300",
       kInvalid, "standoff_m"},
      {"KinIkNoTarget", "Kinematics.SolveIk", "current {" + ArmState(home) + "}", kInvalid,
       "target"},
      {"KinIkNoCurrent", "Kinematics.SolveIk", "pose {" + pose_ok + "}", kInvalid, "current"},
      {"KinIkNanPose", "Kinematics.SolveIk",
       "pose {position {x: nan} orientation {w: 1}} current {" + ArmState(home) + "}", kInvalid,
       "pose"},
      {"KinIkNonUnitQuaternion", "Kinematics.SolveIk",
       "pose {position {x: 0.4} orientation {w: 3}} current {" + ArmState(home) + "}", kInvalid,
       "unit quaternion"},
      {"KinIkHugePose", "Kinematics.SolveIk",
       "pose {position {x: 1e300 y: 1e300} orientation {w: 1}} current {" + ArmState(home) + "}",
       kInvalid, "pose"},
      {"KinIkNanCurrent", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {" + ArmState("-2.4 1.2 nan 0 -1.5 0") + "}", kInvalid,
       "arm_joint_3"},
      {"KinIkMissingJoint", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {name: 'arm_joint_1' position: 0}", kInvalid, "arm_joint_2"},
      {"KinIkNamesWithoutPositions", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {name: 'arm_joint_1' name: 'arm_joint_2' position: 0}",
       kInvalid, "names"},
      {"KinIkNegativeTolerance", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {" + ArmState(home) + "} pitch_tolerance: -0.1", kInvalid,
       "pitch_tolerance"},
      {"KinIkNanTolerance", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {" + ArmState(home) + "} pitch_tolerance: nan", kInvalid,
       "pitch_tolerance"},
      {"KinIkUnknownMode", "Kinematics.SolveIk",
       "pose {" + pose_ok + "} current {" + ArmState(home) + "} mode: 9", kInvalid, "mode"},
      {"KinIkNanPoi", "Kinematics.SolveIk", "poi {y: nan} current {" + ArmState(home) + "}",
       kInvalid, "poi"},
      {"KinIkOutOfReach", "Kinematics.SolveIk",
       "pose {position {x: 40} orientation {w: 1}} current {" + ArmState(home) + "}", kRange,
       "reach"},
      {"KinPlanNoStart", "Kinematics.PlanPath", "goal {" + ArmState(home) + "}", kInvalid, "start"},
      {"KinPlanNanGoal", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState("-2.4 1.2 2.3 0 nan 0") + "}", kInvalid,
       "arm_joint_5"},
      {"KinPlanUnknownPlanner", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) + "} planner: 'Teleport'", kInvalid,
       "Teleport"},
      {"KinPlanNegativeTime", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) + "} max_planning_time_s: -1",
       kInvalid, "max_planning_time_s"},
      {"KinPlanNanTime", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) + "} max_planning_time_s: nan",
       kInvalid, "max_planning_time_s"},
      {"KinPlanHugeTime", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) + "} max_planning_time_s: 1e300",
       kInvalid, "max_planning_time_s"},
      {"KinPlanNegativeZone", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) + "} allowed_zone_radius_m: -1",
       kInvalid, "allowed_zone_radius_m"},
      {"KinPlanNanZoneCenter", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) +
           "} allowed_zone_center {x: nan} allowed_zone_radius_m: 0.1",
       kInvalid, "allowed_zone_center"},
      {"KinPlanVoxelsZeroResolution", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) +
           "} voxels {resolution_m: nan centers {x: 1}}",
       kInvalid, "resolution"},
      {"KinPlanVoxelsNanCenter", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) +
           "} voxels {resolution_m: 0.1 centers {x: nan}}",
       kInvalid, "voxel"},
      {"KinPlanVoxelsFarCenter", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) +
           "} voxels {resolution_m: 0.0001 centers {x: 1e6}}",
       kInvalid, "voxel"},
      {"KinPlanVoxelsOtherFrame", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState(home) +
           "} voxels {frame_id: 'moon' resolution_m: 0.1 centers {x: 1}}",
       kInvalid, "moon"},
      {"KinCheckEmpty", "Kinematics.CheckPath", "", kInvalid, "trajectory"},
      {"KinCheckTimesDecrease", "Kinematics.CheckPath",
       "trajectory {" +
           Trajectory(Point6(home, 2'000'000'000) +
                      Point6("-2.4 1.2 2.2 0 -1.5 0", 1'000'000'000)) +
           "}",
       kInvalid, "time_from_start"},
      {"KinCheckNan", "Kinematics.CheckPath",
       "trajectory {" + Trajectory(Point6("-2.4 1.2 2.3 nan -1.5 0", 0)) + "}", kInvalid, "nan"},
      {"KinCheckVelocityCount", "Kinematics.CheckPath",
       "trajectory { joint_names: 'arm_joint_1' points { positions: -0.1 velocities: 0 "
       "velocities: 0 } }",
       kInvalid, "2 velocities for 1 joint names"},
      {"KinCheckInfiniteAcceleration", "Kinematics.CheckPath",
       "trajectory { joint_names: 'arm_joint_1' points { positions: -0.1 accelerations: inf } }",
       kInvalid, "accelerations[0] is not finite"},
      {"KinCheckWrongCount", "Kinematics.CheckPath",
       "trajectory {" + Trajectory(Point6("0 0", 0)) + "}", kInvalid, "positions"},
      {"KinCheckUnknownJoint", "Kinematics.CheckPath",
       "trajectory { joint_names: 'elbow' points { positions: 0 } }", kInvalid,
       "does not give arm joint"},
      {"KinCheckVoxelsNegativeResolution", "Kinematics.CheckPath",
       "trajectory {" + Trajectory(Point6(home, 0)) +
           "} voxels {resolution_m: -0.1 centers {x: 1}}",
       kInvalid, "resolution"},
  };
  return cases;
}

}  // namespace designate::testing
