#pragma once

// The Designate pipeline, SPEC steps 3-10, over the three ports of ports.h:
//   RAY      camera pose at the clicked frame's stamp, pixel -> ray in B
//   ESTIMATE the POI estimate from the workspace sphere and the ground
//   AIM      plan how each 3D sensor covers the ray's segment and take the one that needs the
//            least device time (a frame sensor that sees it already, then one to point, then a
//            sweep); reuse the map when that sensor's last data covers the segment, is fresh (a
//            frame sensor's: taken after the clicked frame) and holds a hit along the ray;
//            otherwise point the sensor (skipped when it sees the segment already)
//   SCAN     sweep the window, or take one frame, into the map (skipped on reuse)
//   REFINE   refined ray cast; nothing found past the sphere is OUT_OF_RANGE (out of reach); a POI
//            with no surface fitted, below min_confidence, on a surface the ray grazes beyond
//            max_incidence_deg, or found beyond max_passed_m past the first points along the ray
//            is FAILED_PRECONDITION (click again)
//   GOAL     goal pose at the standoff
//   IK       every solution, nearest first
//   PLAN     a collision-checked path to the nearest solution; when its goal is in collision or
//            no path is found in time, the next solutions, up to max_solutions_tried; an invalid
//            start ends the search (no goal helps then)
//   APPROACH with a mobile base, when IK finds no solution or PLAN no path from where the robot
//            stands: the nearest base pose by drive time from which the arm has an IK solution
//            and whose drive is free in the map (approach.h). Without execute and
//            allow_base_motion it ends OUT_OF_RANGE with the suggestion; with both, the base
//            drives there (stopping when cancelled, or when newer data in the map blocks the
//            rest of the way), then ESTIMATE to PLAN run again along a ray from the camera's new
//            pose through the POI: the sensor looks again and the POI is refined again
//   MOVE     only with execute: the checked path, stopping when cancelled
// Every stage's failure is returned with its code and a message that starts with the stage
// ("PLAN: kinematics: ..."); cancellation is checked after each stage and during SCAN and MOVE.
// Each stage's wall time is split into device time (reported by the devices) and compute time.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "libs/common/mutex.h"
#include "libs/orchestration/approach.h"
#include "libs/orchestration/designation_options.h"
#include "libs/orchestration/ports.h"
#include "libs/orchestration/write_failures.h"
#include "libs/robot_model/transform_buffer.h"

namespace designate::orchestration {

enum class Stage {
  kRay,
  kEstimate,
  kAim,
  kScan,
  kRefine,
  kGoal,
  kIk,
  kPlan,
  kMove,
  kDone,
  kApproach
};
/// "RAY", "ESTIMATE", ... as the API names them.
const char* StageName(Stage stage);

/// The arm's joints out of every joint (`all`), in the arm's order; names `all` lacks are left
/// out (kinematics names them).
JointState ArmJoints(const JointState& all, const std::vector<std::string>& arm_joint_names);

/// What the pipeline knows of the robot; the history is fed by the caller (and by the pipeline
/// with every joint state it reads) and must outlive the designation.
struct RobotContext {
  std::string base_frame;  // B.
  std::vector<std::string> arm_joint_names;
  std::vector<std::string> ptu_joint_names;  // pan, tilt; empty without a PTU.
  /// The 3D sensors (empty: one the perception service is configured for, swept).
  std::vector<RangeSensorInfo> sensors;
  RobotBounds bounds;
  robot_model::TransformBuffer* history = nullptr;  // not owned.
  /// Where a joint state the history refused is counted (not owned; null: not counted).
  WriteFailures* write_failures = nullptr;
  /// The frame perception's map is in (empty: B). With a base, its odometry frame.
  std::string map_frame;
  std::optional<MobileBaseInfo> base;  // empty: the arm base never moves.
};

/// Whether the arm has an IK solution, from `current`, for the goal pose `standoff_m` off
/// p_BoPoi_B (GOAL and IK's calls): false when no goal pose can be made there (INVALID_ARGUMENT)
/// or it has no solution (OUT_OF_RANGE); the port's other errors as they came.
absl::StatusOr<bool> HasIkSolution(Kinematics& kinematics, const Eigen::Vector3d& p_BoPoi_B,
                                   double standoff_m, const JointState& current);

/// X_to_from at `stamp_ns` from the robot's joint history; an error names both frames and the
/// stamp.
absl::StatusOr<Eigen::Isometry3d> LookupPose(const RobotContext& robot, const std::string& to,
                                             const std::string& from, int64_t stamp_ns);

/// Where the base is to stand for the arm to reach the POI, and the drive there.
struct ApproachPlan {
  geometry::Pose2d goal;              // base_link in the odometry frame.
  std::vector<geometry::Pose2d> via;  // driven through first (empty: straight to the goal).
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // forward, left (m), heading (rad).
  double distance_m = 0, drive_time_s = 0;
  bool driven = false;
  // For drawing, on the ground, in B as the robot stood when the approach was chosen: the
  // footprint's corners at the goal, and the base link's route (now, each via, the goal).
  std::vector<Eigen::Vector3d> outline_B, route_B;
};

/// The last sweep or frame that went into the map, shared by the designations of one robot. A
/// designation takes a Turn for its AIM and SCAN: one at a time (the 3D sensors are one robot's),
/// and the next may reuse what the last one took. Thread-safe.
class SweepMemory {
 public:
  struct Sweep {
    std::string sensor_id;
    double pan = 0, tilt_min = 0, tilt_max = 0;  // radians (a frame sensor: where the PTU was).
    int64_t stamp_ns = 0;                        // robot clock; the data was taken after this.
  };

  /// The memory held for one AIM and SCAN; other designations wait for it.
  class ABSL_SCOPED_LOCKABLE Turn {
   public:
    explicit Turn(SweepMemory* memory) ABSL_EXCLUSIVE_LOCK_FUNCTION(memory->mutex_)
        : memory_(memory) {
      memory_->mutex_.Lock();
    }
    ~Turn() ABSL_UNLOCK_FUNCTION() { memory_->mutex_.Unlock(); }
    Turn(const Turn&) = delete;
    Turn& operator=(const Turn&) = delete;
    // A Turn holds the lock for its whole life, which clang's analysis cannot see from here.
    const std::optional<Sweep>& last() const ABSL_NO_THREAD_SAFETY_ANALYSIS {
      return memory_->last_;
    }
    void Remember(Sweep sweep) ABSL_NO_THREAD_SAFETY_ANALYSIS { memory_->last_ = std::move(sweep); }

   private:
    SweepMemory* memory_;
  };

  /// Forgets the last sweep (the sensor points elsewhere now); waits for a turn under way.
  void Forget() ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    last_.reset();
  }
  /// The last sweep, for a caller that holds no turn.
  std::optional<Sweep> last() const ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    return last_;
  }

 private:
  mutable Mutex mutex_;
  std::optional<Sweep> last_ ABSL_GUARDED_BY(mutex_);
};

struct StageTime {
  Stage stage = Stage::kRay;
  int64_t device_ns = 0, compute_ns = 0;
};

/// What a designation found, as far as it got.
struct DesignationResult {
  std::optional<CameraView> camera;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  // at camera_stamp_ns.
  int64_t camera_stamp_ns = 0;
  std::optional<Eigen::Vector3d> p_BoEstimate_B;
  std::optional<Hit> refined;
  std::optional<Eigen::Isometry3d> X_BG;  // the goal pose.
  std::optional<JointState> joint_solution;
  std::string ik_mode;
  Trajectory path;
  bool executed = false;
  bool swept = false;                     // false when the last sweep was reused.
  std::optional<RangeSensorInfo> sensor;  // the one whose data the refined POI came from.
  std::optional<ApproachPlan> approach;   // APPROACH's choice.
  std::vector<StageTime> stage_times;
};

/// A stage's progress. `ray` (RAY), `point` (ESTIMATE, REFINE, in B), `pose` (GOAL), `approach`
/// (APPROACH) and `result` (DONE, and APPROACH's result so far; valid during the call) are set
/// when the stage has one.
struct Event {
  Stage stage = Stage::kRay;
  std::string message;
  std::optional<Ray> ray;
  std::optional<Eigen::Vector3d> point;
  std::optional<Eigen::Isometry3d> pose;
  std::optional<ApproachPlan> approach;  // APPROACH.
  const DesignationResult* result = nullptr;
};

/// Everything one designation works with; ports and memory are borrowed for the call.
struct DesignationPorts {
  Devices* devices = nullptr;
  Perception* perception = nullptr;
  Kinematics* kinematics = nullptr;
};

/// Runs one designation and fills `result` as far as it gets. `emit` receives every event, in
/// order, from the calling thread; `cancelled` is polled. INVALID_ARGUMENT for a bad request
/// (standoff) or options; otherwise the failing stage's status.
absl::Status RunDesignation(const DesignationRequest& request, const RobotContext& robot,
                            const DesignationOptions& options, const DesignationPorts& ports,
                            SweepMemory* sweeps, const std::function<void(const Event&)>& emit,
                            const CancelFn& cancelled, DesignationResult* result);

}  // namespace designate::orchestration
