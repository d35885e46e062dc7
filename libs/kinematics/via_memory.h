#pragma once

// The via points of recent paths, offered to the next plans as PlannerOptions::via_hints. An arm
// that starts each designation from the same stowed pose unfolds the same way to goals near one
// another, so the search an earlier plan paid for is usually reusable: the next plan checks
// start, the earlier via points, goal, and searches only when that is blocked (docs/kinematics.md
// "Via hints"). Nothing here is trusted: every hint is checked as densely as any path.
//
// Thread safety: every method may be called concurrently.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "libs/common/mutex.h"

namespace designate::kinematics {

class ViaMemory {
 public:
  explicit ViaMemory(std::size_t capacity = 8) : capacity_(capacity) {}

  /// Remembers a path's interior waypoints (start and goal excluded) as the newest hint; a path
  /// with none (a straight segment) is not remembered. The same via points remembered again move
  /// to the front; beyond the capacity the oldest are forgotten.
  void Remember(const std::vector<Eigen::VectorXd>& path);

  /// The remembered via points, newest first.
  std::vector<std::vector<Eigen::VectorXd>> Hints() const;

 private:
  std::size_t capacity_;
  mutable Mutex mutex_;
  std::vector<std::vector<Eigen::VectorXd>> newest_first_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace designate::kinematics
