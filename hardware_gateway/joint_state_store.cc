#include "hardware_gateway/joint_state_store.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace designate::hardware {

JointStateStore::JointStateStore(std::vector<std::string> names, Eigen::VectorXd initial,
                                 const DeviceClock* clock)
    : names_(std::move(names)),
      clock_(clock),
      positions_(std::move(initial)),
      velocities_(Eigen::VectorXd::Zero(positions_.size())),
      stamp_ns_(clock->NowNs()) {}

JointSnapshot JointStateStore::Get() const {
  std::lock_guard lock(mutex_);
  return {names_, positions_, velocities_, stamp_ns_};
}

absl::StatusOr<int> JointStateStore::Index(absl::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end())
    return absl::NotFoundError(absl::StrCat("joint '", name, "' is not in the robot"));
  return static_cast<int>(it - names_.begin());
}

void JointStateStore::Set(const std::vector<int>& indices, const Eigen::VectorXd& positions,
                          const Eigen::VectorXd& velocities) {
  const int64_t now = clock_->NowNs();
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < indices.size(); ++i) {
    positions_[indices[i]] = positions[i];
    velocities_[indices[i]] = velocities[i];
  }
  stamp_ns_ = std::max(now, stamp_ns_);
}

void MotionGate::Stop(const std::string& reason) {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  reason_ = reason.empty() ? "no reason given" : reason;
}

void MotionGate::Resume() {
  std::lock_guard lock(mutex_);
  stopped_ = false;
  reason_.clear();
}

bool MotionGate::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_;
}

absl::Status MotionGate::CheckMotionAllowed() const {
  std::lock_guard lock(mutex_);
  if (!stopped_) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrCat("motion is stopped (", reason_, "); call Resume before moving"));
}

}  // namespace designate::hardware
