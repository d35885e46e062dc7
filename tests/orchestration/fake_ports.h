#pragma once

// Fakes of the orchestration library's three ports: each answers what the test sets, records the
// calls it receives, and can fail any call with a given status.

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "libs/orchestration/designation.h"
#include "libs/orchestration/ports.h"
#include "libs/robot_model/transform_buffer.h"
#include "libs/robot_model/urdf_parser.h"

namespace designate::orchestration::testing {

/// The arm the fakes describe: joints shoulder and elbow, and a camera 0.5 m above the shoulder
/// axis (so its pose depends on the joint history), its optical +z along the base's +z.
inline constexpr char kTwoLinkUrdf[] = R"(<robot name="two_link">
  <link name="base"/><link name="upper"/><link name="fore"/><link name="camera"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="camera_mount" type="fixed"><parent link="upper"/><child link="camera"/>
    <origin xyz="0 0 0.5"/></joint>
</robot>)";

/// A per-call failure: set a call's name ("GetCamera", "Scan", ...) to the status it returns.
class Failures {
 public:
  void Set(const std::string& call, absl::Status status) { failures_[call] = std::move(status); }
  absl::Status Of(const std::string& call) const {
    const auto it = failures_.find(call);
    return it == failures_.end() ? absl::OkStatus() : it->second;
  }

 private:
  std::map<std::string, absl::Status> failures_;
};

/// Every call any fake received, in order.
struct CallLog {
  std::vector<std::string> calls;
  int Count(const std::string& call) const {
    int n = 0;
    for (const std::string& c : calls) n += c == call;
    return n;
  }
};

/// What every fake does first: logs the call and answers the failure set for it.
class FakeCalls {
 public:
  FakeCalls(CallLog* log, Failures* failures) : log_(log), failures_(failures) {}

 protected:
  absl::Status Called(const std::string& call) {
    log_->calls.push_back(call);
    return failures_->Of(call);
  }
  CallLog* log_;
  Failures* failures_;
};

class FakeMapWriter final : public MapWriter {
 public:
  FakeMapWriter(CallLog* log, absl::Status finish) : log_(log), finish_(std::move(finish)) {}
  bool Write(ScanChunk chunk) override {
    points_ += std::any_cast<int>(chunk);
    return true;
  }
  absl::StatusOr<InsertSummary> Finish() override {
    log_->calls.push_back("InsertFinish");
    if (!finish_.ok()) return finish_;
    return InsertSummary{
        .points_received = points_, .points_inserted = points_, .points_self_filtered = 0};
  }

 private:
  CallLog* log_;
  absl::Status finish_;
  uint64_t points_ = 0;
};

class FakeDevices final : public Devices, FakeCalls {
 public:
  FakeDevices(CallLog* log, Failures* failures) : FakeCalls(log, failures) {}

  absl::StatusOr<CameraView> GetCamera(const std::string& camera_id) override {
    if (absl::Status s = Called("GetCamera"); !s.ok()) return s;
    camera::CameraCalibration calibration{
        .width = 640, .height = 480, .K = {500, 0, 320, 0, 500, 240, 0, 0, 1}};
    return CameraView{.camera_id = camera_id, .frame_id = camera_frame, .calibration = calibration};
  }
  absl::StatusOr<JointState> GetJointState(int64_t at_ns) override {
    if (at_ns != 0) {  // the device layer's history: the shoulder at past_shoulder back to oldest.
      if (absl::Status s = Called("GetJointStateAt"); !s.ok()) return s;
      if (at_ns < oldest_joint_stamp_ns) {
        return absl::OutOfRangeError(absl::StrCat("time ", at_ns, " is before the oldest"));
      }
      return JointState{
          .stamp_ns = at_ns, .names = {"shoulder", "elbow"}, .positions = {past_shoulder, 0.2}};
    }
    if (absl::Status s = Called("GetJointState"); !s.ok()) return s;
    stamp_ns += 1'000'000;  // 1 ms between readings.
    return JointState{
        .stamp_ns = stamp_ns, .names = {"shoulder", "elbow"}, .positions = {0.1, 0.2}};
  }
  absl::StatusOr<int64_t> Aim(double pan, double tilt) override {
    if (absl::Status s = Called("Aim"); !s.ok()) return s;
    aimed_pan = pan;
    aimed_tilt = tilt;
    return aim_device_ns;
  }
  absl::StatusOr<int64_t> Scan(const std::string& sensor_id, const ScanPlan& window, MapWriter& map,
                               const CancelFn& cancelled) override {
    if (absl::Status s = Called("Scan"); !s.ok()) return s;
    scanned_sensor = sensor_id;
    scanned_range = window.tilt_range;
    for (int line = 0; line < 4 && !cancelled(); ++line) map.Write(ScanChunk(250));
    return int64_t{2'000'000'000};
  }
  absl::StatusOr<bool> Execute(const Trajectory& trajectory,
                               const std::function<void(double)>& progress,
                               const CancelFn& cancelled) override {
    if (absl::Status s = Called("Execute"); !s.ok()) return s;
    executed_points = static_cast<int>(trajectory.points.size());
    for (double f : {0.25, 0.5, 0.75, 1.0}) {
      if (cancelled()) return false;
      progress(f);
      if (on_progress) on_progress(f);
    }
    return true;
  }

  std::string camera_frame = "camera";
  int64_t stamp_ns = 1'000'000'000;
  int64_t oldest_joint_stamp_ns = 0;  // the device layer's history begins here.
  double past_shoulder = 0.1;
  int64_t aim_device_ns = 500'000'000;
  double aimed_pan = 0, aimed_tilt = 0, scanned_range = 0;
  std::string scanned_sensor;
  int executed_points = 0;
  std::function<void(double)> on_progress;
};

class FakePerception final : public Perception, FakeCalls {
 public:
  FakePerception(CallLog* log, Failures* failures) : FakeCalls(log, failures) {}

  absl::StatusOr<Ray> PixelToRay(const CameraView&, const Eigen::Vector2d&,
                                 const Eigen::Isometry3d& X_BC,
                                 const std::string& base_frame) override {
    if (absl::Status s = Called("PixelToRay"); !s.ok()) return s;
    return Ray{.frame_id = base_frame,
               .origin = X_BC.translation(),
               .direction = Eigen::Vector3d::UnitX()};
  }
  absl::StatusOr<PoiEstimate> EstimatePoi(const Ray& ray, const RobotBounds&) override {
    if (absl::Status s = Called("EstimatePoi"); !s.ok()) return s;
    return PoiEstimate{.frame_id = ray.frame_id,
                       .p_FoPoi_F = ray.origin + 0.8 * ray.direction,
                       .distance_m = 0.8,
                       .source = estimate_source,
                       .segment_valid = true,
                       .segment_near_m = 0.2,
                       .segment_far_m = 1.1};
  }
  absl::StatusOr<ScanPlan> PlanScan(const Ray&, const PoiEstimate&, const JointState&,
                                    const RangeSensorInfo& sensor,
                                    const std::vector<std::string>& ptu_joint_names) override {
    if (absl::Status s = Called("PlanScan"); !s.ok()) return s;
    planned_sensors.push_back(sensor.id);
    planned_ptu_joints = ptu_joint_names;
    const auto it = plans.find(sensor.id);
    return it == plans.end() ? absl::StatusOr<ScanPlan>(window) : it->second;
  }
  absl::StatusOr<CastOutcome> CastRay(const Ray& ray, CastMode mode) override {
    if (absl::Status s = Called(mode == CastMode::kPaper ? "CastPaper" : "CastRefined"); !s.ok())
      return s;
    const bool hit = mode == CastMode::kPaper ? paper_hits : refined_hits;
    if (!hit) return CastOutcome{.miss_reason = "nothing along the ray holds 5 points"};
    return CastOutcome{.hit = Hit{.frame_id = ray.frame_id,
                                  .p_FoPoi_F = ray.origin + refined_distance_m * ray.direction,
                                  .distance_m = refined_distance_m,
                                  .confidence = refined_confidence,
                                  .refined = refined_fitted,
                                  .fit_rms_m = 0.002,
                                  .incidence_rad = refined_incidence_rad,
                                  .points_fitted = 40,
                                  .passed_m = refined_passed_m}};
  }
  absl::StatusOr<std::unique_ptr<MapWriter>> BeginInsert() override {
    if (absl::Status s = Called("BeginInsert"); !s.ok()) return s;
    return std::make_unique<FakeMapWriter>(log_, failures_->Of("InsertFinish"));
  }
  absl::StatusOr<VoxelSet> GetOccupiedVoxels(const MapRegion& within) override {
    voxels_within.push_back(within);
    if (absl::Status s = Called("GetOccupiedVoxels"); !s.ok()) return s;
    return VoxelSet{.frame_id = "base", .resolution_m = 0.0762, .centers = {{0.75, 0, 0}}};
  }
  absl::StatusOr<int64_t> NewestScanStamp() override {
    if (absl::Status s = Called("NewestScanStamp"); !s.ok()) return s;
    return newest_scan_stamp_ns;
  }

  std::vector<MapRegion> voxels_within;  // each GetOccupiedVoxels call's region.
  EstimateSource estimate_source = EstimateSource::kSphere;
  int64_t newest_scan_stamp_ns = 0;  // what the map's newest scan says (a continuous feed).
  ScanPlan window{.pan = 0.3, .tilt_center = 0.5, .tilt_range = 0.2};
  std::map<std::string, absl::StatusOr<ScanPlan>> plans;  // by sensor id; others: window.
  std::vector<std::string> planned_sensors, planned_ptu_joints;
  bool paper_hits = true, refined_hits = true;
  bool refined_fitted = true;  // the refined hit came from a fitted surface.
  double refined_confidence = 0.9;
  double refined_incidence_rad = 0.5;
  double refined_passed_m = 0.05;
  double refined_distance_m = 0.75;  // along the ray; the sphere's segment ends at 1.1 m.
};

class FakeKinematics final : public Kinematics, FakeCalls {
 public:
  FakeKinematics(CallLog* log, Failures* failures) : FakeCalls(log, failures) {}

  absl::StatusOr<Eigen::Isometry3d> ComputeGoalPose(const Eigen::Vector3d& p_BoPoi_B,
                                                    double standoff_m) override {
    if (absl::Status s = Called("ComputeGoalPose"); !s.ok()) return s;
    goal_standoff_m = standoff_m;
    Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();
    X_BG.translation() = p_BoPoi_B - standoff_m * Eigen::Vector3d::UnitX();
    return X_BG;
  }
  absl::StatusOr<IkSolutions> SolveIk(const Eigen::Isometry3d&,
                                      const JointState& current) override {
    if (absl::Status s = Called("SolveIk"); !s.ok()) return s;
    ik_current = current;
    IkSolutions out{.mode = "6D"};
    for (int k = 0; k < solution_count; ++k) {  // solution k has shoulder = k.
      out.solutions.push_back(
          {.names = {"shoulder", "elbow"}, .positions = {static_cast<double>(k), 0.0}});
      out.distances.push_back(1.0 + k);
    }
    return out;
  }
  absl::StatusOr<PathPlan> PlanPath(const PathRequest& request, const CancelFn&) override {
    if (absl::Status s = Called("PlanPath"); !s.ok()) return s;
    planned_goals.push_back(static_cast<int>(request.goal.positions[0]));
    last_request = request;
    const auto it = outcomes.find(planned_goals.back());
    const PlanOutcome outcome = it == outcomes.end() ? PlanOutcome::kExact : it->second;
    PathPlan plan{.outcome = outcome, .message = PlanOutcomeName(outcome)};
    if (outcome == PlanOutcome::kExact) {
      plan.trajectory = {
          .joint_names = {"shoulder", "elbow"},
          .points = {{.positions = {0.1, 0.2}, .time_from_start_ns = 0},
                     {.positions = request.goal.positions, .time_from_start_ns = 1'500'000'000}}};
    }
    return plan;
  }

  int solution_count = 3;
  std::map<int, PlanOutcome> outcomes;  // by solution index; EXACT when absent.
  std::vector<int> planned_goals;
  PathRequest last_request;
  JointState ik_current;
  double goal_standoff_m = 0;
};

/// A test over the fakes: the two-link arm's joint history, the three fakes sharing one call log
/// and one set of failures, and the robot as the pipeline sees it.
class FakePortsTest : public ::testing::Test {
 protected:
  FakePortsTest()
      : history_(*robot_model::TransformBuffer::Create(*robot_model::ParseUrdf(kTwoLinkUrdf),
                                                       {.history_s = 60})),
        devices_(&log_, &failures_),
        perception_(&log_, &failures_),
        kinematics_(&log_, &failures_) {
    robot_ = {.base_frame = "base",
              .arm_joint_names = {"shoulder", "elbow"},
              .bounds = {.workspace_radius_m = 1.0},
              .history = history_.get()};
  }
  DesignationPorts Ports() {
    return {.devices = &devices_, .perception = &perception_, .kinematics = &kinematics_};
  }

  std::unique_ptr<robot_model::TransformBuffer> history_;
  CallLog log_;
  Failures failures_;
  FakeDevices devices_;
  FakePerception perception_;
  FakeKinematics kinematics_;
  RobotContext robot_;
};

}  // namespace designate::orchestration::testing
