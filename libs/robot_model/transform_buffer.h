#pragma once

// Where every frame of the robot was at a given time: the URDF's links (posed by timestamped
// joint states) plus static frames mounted on them or above the root (measured mounts, a "world"
// frame). The SPEC needs this to express a pixel ray with the camera pose *at the frame's capture
// time*, after the mast or PTU may have moved.
//
// Frames form one tree or several: an unknown parent named in AddStaticTransform becomes a new top
// frame. X_AB between frames in different trees is NOT_FOUND.
//
// Time: stamps are nanoseconds on the robot's clock (> 0). Joint states are kept for
// options.history_s behind the newest one. A query at time t interpolates linearly between the
// two states around t (the shorter way round for continuous joints); a query up to
// options.hold_latest_s past the newest state uses the newest one (joint states may lag a camera
// frame by a control period); any other time outside the kept history is OUT_OF_RANGE. A transform
// that crosses no movable joint holds at every time.
//
// Thread safety: every method may be called from any thread; the buffer locks internally.

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "libs/common/mutex.h"
#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

struct TransformBufferOptions {
  double history_s = 10.0;     // seconds of joint states kept behind the newest.
  double hold_latest_s = 0.1;  // seconds past the newest state that still resolve to it.

  /// INVALID_ARGUMENT naming the option when history_s is not positive or hold_latest_s is
  /// negative (or either is not finite).
  absl::Status Validate() const;
};

class TransformBuffer {
 public:
  /// INVALID_ARGUMENT when the options are invalid.
  static absl::StatusOr<std::unique_ptr<TransformBuffer>> Create(
      RobotModel model, TransformBufferOptions options = {});

  const RobotModel& model() const { return model_; }

  /// Declares frame `child` fixed at X_PC in frame `parent`. The child is a new frame, or the
  /// URDF's root link (to hang the robot under, say, "world"); restating a static transform updates
  /// it. INVALID_ARGUMENT when the child is a non-root URDF link, already has another parent, the
  /// transform would close a cycle, or X_PC is not finite.
  absl::Status AddStaticTransform(absl::string_view parent, absl::string_view child,
                                  const Eigen::Isometry3d& X_PC);

  /// Records the named joints' positions at stamp_ns. Joints left out keep their value from the
  /// state before this one (the model's default positions for the first). Unknown joint:
  /// NOT_FOUND; NaN, a mimic or fixed joint, a stamp <= 0: INVALID_ARGUMENT. The buffer is
  /// unchanged after an error. A stamp more than history_s before the newest kept state means
  /// the source's clock went back (a restarted device layer): the history starts again from it.
  absl::Status AddJointState(int64_t stamp_ns, const std::vector<std::string>& names,
                             const std::vector<double>& positions);

  /// The model's positions q at stamp_ns (0 = the newest state). FAILED_PRECONDITION before any
  /// joint state; OUT_OF_RANGE outside the kept history.
  absl::StatusOr<Eigen::VectorXd> PositionsAt(int64_t stamp_ns) const;

  /// X_AB at stamp_ns (0 = newest): the pose of frame B in frame A. Unknown frame or frames in
  /// different trees: NOT_FOUND; time errors as PositionsAt (only when a movable joint lies
  /// between A and B).
  absl::StatusOr<Eigen::Isometry3d> LookupTransform(absl::string_view frame_a,
                                                    absl::string_view frame_b,
                                                    int64_t stamp_ns) const;

  bool HasFrame(absl::string_view frame) const;

  /// Whether a joint state at stamp_ns would be kept beside the newest one: true when the buffer
  /// is empty or the stamp is at most history_s before the newest (older ones mean the source's
  /// clock went back, and AddJointState starts the history again from them).
  bool WouldKeep(int64_t stamp_ns) const;

  /// Stamps of the oldest and newest kept joint states, if any.
  std::optional<std::pair<int64_t, int64_t>> HistoryRange() const;

 private:
  /// An edge from a frame up to its parent: a URDF joint, or a static transform.
  struct ParentEdge {
    std::string parent;
    int joint = -1;  // index into the model's joints, or -1 for a static transform.
    Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();  // static transforms only.
  };

  TransformBuffer(RobotModel model, TransformBufferOptions options);
  bool WouldKeepLocked(int64_t stamp_ns) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  std::vector<std::string> AncestryLocked(const std::string& frame) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  absl::StatusOr<Eigen::VectorXd> PositionsAtLocked(int64_t stamp_ns) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  Eigen::Isometry3d PoseInAncestorLocked(const std::string& frame, const std::string& ancestor,
                                         const Eigen::VectorXd& q) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  bool CrossesMovableJointLocked(const std::string& frame, const std::string& ancestor) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  Eigen::VectorXd Interpolate(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                              double alpha) const;

  const RobotModel model_;
  const TransformBufferOptions options_;
  mutable Mutex mutex_;
  std::unordered_map<std::string, std::optional<ParentEdge>> frames_
      ABSL_GUARDED_BY(mutex_);                                         // frame -> edge up.
  std::map<int64_t, Eigen::VectorXd> states_ ABSL_GUARDED_BY(mutex_);  // stamp -> q.
};

}  // namespace designate::robot_model
