#pragma once

// The state of one designation while it runs, and its stages as methods. Internal to
// libs/orchestration: RunDesignation (designation.h) is the only way in. The methods live in the
// file of their job:
//   designation.cc     Go (the order of the stages), RAY, ESTIMATE, frames and the joint history
//   acquisition.cc     AIM and SCAN: choose the sensor, reuse, point, scan into the map, await a
//                      stream; APPROACH's looks at unseen ground go through the same ScanIntoMap
//   arm_stages.cc      REFINE (its verdict is refine_verdict.h), GOAL, IK, PLAN, MOVE
//   approach_stage.cc  APPROACH and the second pass from where the base stopped
//
// Frames: B is the arm base frame as the robot stands now; M is perception's map frame (B itself
// when the map is in B); O is the odometry frame. X_MB_ is B in M at the last UpdateMapPose.
// Thread safety: one thread, the caller's; the sweep memory is shared and locked where used.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "libs/orchestration/designation.h"
#include "libs/orchestration/stage_timer.h"

namespace designate::orchestration::internal {

/// `status` with its message prefixed by the stage ("PLAN: ..."); OK stays OK.
absl::Status AtStage(Stage stage, const absl::Status& status);

class DesignationRun {
 public:
  DesignationRun(const DesignationRequest& request, const RobotContext& robot,
                 const DesignationOptions& options, const DesignationPorts& ports,
                 SweepMemory* sweeps, const std::function<void(const Event&)>& emit,
                 const CancelFn& cancelled, DesignationResult* result)
      : request_(request),
        robot_(robot),
        options_(options),
        ports_(ports),
        sweeps_(sweeps),
        emit_(emit),
        cancelled_(cancelled),
        result_(result) {}

  /// Every stage in order, to DONE or the first failure.
  absl::Status Go(double standoff_m);

 private:
  // --- designation.cc: events, cancellation, frames, RAY and ESTIMATE.
  void Emit(Stage stage, std::string message) {
    emit_(Event{.stage = stage, .message = std::move(message)});
  }
  absl::Status Cancelled(Stage stage) const;
  /// The joints now, into the history too (the camera pose at a stamp is looked up there).
  absl::StatusOr<JointState> JointsNow(Stage stage);
  /// Every joint at the stamp (the model's q), from our history or the devices'.
  absl::StatusOr<Eigen::VectorXd> PositionsAt(int64_t stamp_ns);
  absl::Status RefuseSelfClick(const orchestration::Ray& ray_B, const Eigen::VectorXd& q,
                               int64_t stamp_ns);
  absl::StatusOr<Eigen::Isometry3d> BaseNowFromBaseAt(int64_t stamp_ns) const;
  /// The stamp the map's data must be newer than: the clicked frame's, or after a drive.
  int64_t ClickStamp() const {
    return std::max(data_after_ns_,
                    request_.frame_stamp_ns == 0 ? now_.stamp_ns : request_.frame_stamp_ns);
  }
  absl::Status Ray();
  absl::Status Estimate();
  bool ExtendToTheGround();
  absl::StatusOr<Eigen::Isometry3d> Lookup(Stage stage, const std::string& to,
                                           const std::string& from, int64_t stamp_ns) const;
  /// The map frame M (perception's).
  const std::string& MapFrame() const {
    return robot_.map_frame.empty() ? robot_.base_frame : robot_.map_frame;
  }
  absl::Status UpdateMapPose(Stage stage);
  /// A ray or an estimate in B, re-expressed in M.
  orchestration::Ray InMap(const orchestration::Ray& ray_B) const;
  PoiEstimate InMap(const PoiEstimate& estimate_B) const;
  /// A hit perception found in M, re-expressed in B. INTERNAL when it is in another frame.
  absl::StatusOr<Hit> InBase(const Hit& hit_M) const;

  // --- acquisition.cc: AIM and SCAN.
  absl::Status Acquire();
  absl::Status ChooseSensor(ScanPlan* window);
  absl::StatusOr<bool> CanReuse(const ScanPlan& window, const SweepMemory::Turn& turn);
  absl::Status Aim(const ScanPlan& window, StageTimer* timer);
  absl::Status Scan(const ScanPlan& window, SweepMemory::Turn* turn);
  absl::Status AwaitStream();
  /// The chosen sensor's data over `window` into the map: device time into `timer`, CANCELLED
  /// (at `stage`) once cancelled, else the first error of the scan or the insertion.
  absl::StatusOr<InsertSummary> ScanIntoMap(Stage stage, const ScanPlan& window, StageTimer* timer);
  /// One look of the 3D sensor at the unseen ground (O) along a drive, into the map.
  absl::Status LookAtUnseen(const std::vector<Eigen::Vector3d>& unseen_O,
                            const Eigen::Isometry3d& X_OB, StageTimer* timer);
  void ForgetSweep();

  // --- arm_stages.cc: REFINE to PLAN, and MOVE.
  absl::Status Refine();
  absl::Status Goal(double standoff_m);
  absl::Status Ik();
  absl::Status Plan(double standoff_m);
  absl::StatusOr<bool> PlanTo(size_t k, double standoff_m, const VoxelSet& voxels,
                              std::string* failures);
  absl::Status Move();
  /// IK and PLAN from where the robot stands.
  absl::Status Reach(double standoff_m) {
    if (absl::Status s = Ik(); !s.ok()) return s;
    return Plan(standoff_m);
  }

  // --- approach_stage.cc: APPROACH.
  /// No IK solution, or no path to any: a base pose elsewhere may have one.
  static bool NeedsApproach(const absl::Status& status) {
    return status.code() == absl::StatusCode::kOutOfRange ||
           status.code() == absl::StatusCode::kAborted;
  }
  absl::Status Approach(double standoff_m, const absl::Status& from_here);
  struct Search {
    std::optional<ApproachRoute> chosen;
    std::optional<GroundMap::Verdict> refusal;  // the first candidate the map refused,
    ApproachCandidate refused;                  // which the arm could work from.
    int ik_checks = 0;
  };
  /// `reachable`: one per candidate, ReachableFrom's answer once asked (-1: not yet); the
  /// arm's IK from a pose does not change with the map, so every search of one APPROACH shares it.
  absl::StatusOr<Search> SearchApproach(const GroundMap& ground, const geometry::Pose2d& now,
                                        const std::vector<ApproachCandidate>& candidates,
                                        const Eigen::Isometry3d& X_BaseB, double standoff_m,
                                        std::vector<int8_t>* reachable);
  absl::StatusOr<Search> SearchWithLooks(const geometry::Pose2d& now,
                                         const std::vector<ApproachCandidate>& candidates,
                                         const Eigen::Isometry3d& X_OB,
                                         const Eigen::Isometry3d& X_BaseB, double standoff_m,
                                         StageTimer* timer);
  absl::Status DriveOrSuggest(const geometry::Pose2d& now, const ApproachRoute& route,
                              const std::string& here, StageTimer* timer);
  absl::StatusOr<bool> ReachableFrom(const geometry::Pose2d& pose, const Eigen::Isometry3d& X_BaseB,
                                     double standoff_m);
  absl::Status DrawingOf(const geometry::Pose2d& now, ApproachPlan* plan) const;
  absl::Status Drive(const ApproachPlan& plan, StageTimer* timer);
  std::optional<GroundMap::Verdict> BlockedAhead(const std::vector<geometry::Pose2d>& legs,
                                                 size_t leg);
  absl::StatusOr<GroundMap> GroundNow(const geometry::Pose2d& standing);
  absl::Status AgainFromHere(double standoff_m);
  /// The base's pose in the odometry frame, from its joints in `joints`.
  absl::StatusOr<geometry::Pose2d> BasePose(const JointState& joints) const;
  std::vector<Eigen::Vector2d> Footprint() const { return robot_.base->footprint; }

  const DesignationRequest& request_;
  const RobotContext& robot_;
  const DesignationOptions& options_;
  const DesignationPorts& ports_;
  SweepMemory* sweeps_;
  const std::function<void(const Event&)>& emit_;
  const CancelFn& cancelled_;
  DesignationResult* result_;
  JointState now_;                         // every joint, at RAY (and after each look or drive).
  std::optional<RangeSensorInfo> sensor_;  // AIM's choice.
  orchestration::Ray ray_B_;
  PoiEstimate estimate_B_;
  double sphere_exit_m_ = 0;  // where the ray leaves the workspace sphere (before any extension).
  JointState current_;        // the arm's joints, at IK.
  std::vector<JointState> solutions_;
  Eigen::Isometry3d X_MB_ = Eigen::Isometry3d::Identity();  // B in the map frame, now.
  int64_t data_after_ns_ = 0;  // after a drive: the map's data must be newer than this.
};

}  // namespace designate::orchestration::internal
