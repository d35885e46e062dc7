#pragma once

// The latest position of every actuated joint of the robot (arm, PTU, anything the URDF has), in
// the robot model's q order, stamped with the rig clock. Devices write their joints; everyone
// reads consistent snapshots. Thread safe.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "hardware_gateway/device_clock.h"
#include "libs/common/mutex.h"

namespace designate::hardware {

struct JointSnapshot {
  std::vector<std::string> names;
  Eigen::VectorXd positions;   // rad or m.
  Eigen::VectorXd velocities;  // rad/s or m/s.
  int64_t stamp_ns = 0;
};

class JointStateStore {
 public:
  JointStateStore(std::vector<std::string> names, Eigen::VectorXd initial,
                  const DeviceClock* clock);

  /// The latest state, stamped now (joints hold until written again).
  JointSnapshot Get() const;
  const std::vector<std::string>& names() const { return names_; }

  /// Index of a joint in the snapshot's order; NOT_FOUND naming it.
  absl::StatusOr<int> Index(absl::string_view name) const;

  /// Writes the joints at `indices` (positions and velocities) and stamps the state now.
  void Set(const std::vector<int>& indices, const Eigen::VectorXd& positions,
           const Eigen::VectorXd& velocities);

  /// The state at `stamp_ns`: linear between the two written states around it, the newest
  /// state after the newest write (joints hold until written again). OUT_OF_RANGE before the
  /// oldest kept state (the last kHistory writes are kept). A real device's line (a lidar scan
  /// stamped by its own clock) takes the pan-tilt pose at its time from here.
  absl::StatusOr<JointSnapshot> At(int64_t stamp_ns) const;

  static constexpr size_t kHistory = 4096;

 private:
  const std::vector<std::string> names_;
  const DeviceClock* clock_;
  mutable Mutex mutex_;
  Eigen::VectorXd positions_ ABSL_GUARDED_BY(mutex_);
  Eigen::VectorXd velocities_ ABSL_GUARDED_BY(mutex_);
  int64_t stamp_ns_ ABSL_GUARDED_BY(mutex_);
  struct Written {
    int64_t stamp_ns;
    Eigen::VectorXd positions, velocities;
  };
  std::deque<Written> history_
      ABSL_GUARDED_BY(mutex_);  // oldest first; the last is the current state.
};

/// The rig-wide emergency stop: once stopped, every motion halts at its next control period and
/// new motion is refused until Resume. Thread safe.
class MotionGate {
 public:
  void Stop(const std::string& reason);
  void Resume();
  bool stopped() const;
  /// OK, or FAILED_PRECONDITION saying motion is stopped (and why) until Resume.
  absl::Status CheckMotionAllowed() const;

 private:
  mutable Mutex mutex_;
  bool stopped_ ABSL_GUARDED_BY(mutex_) = false;
  std::string reason_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace designate::hardware
