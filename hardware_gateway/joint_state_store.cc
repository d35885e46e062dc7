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
      stamp_ns_(clock->NowNs()) {
  history_.push_back({stamp_ns_, positions_, velocities_});
}

JointSnapshot JointStateStore::Get() const {
  MutexLock lock(&mutex_);
  // Joints hold until written again, so the latest state holds now: a still arm's state is
  // stamped now, not at its last change (a frame stamped after that change must find it).
  return {names_, positions_, velocities_, std::max(stamp_ns_, clock_->NowNs())};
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
  MutexLock lock(&mutex_);
  for (size_t i = 0; i < indices.size(); ++i) {
    positions_[indices[i]] = positions[i];
    velocities_[indices[i]] = velocities[i];
  }
  stamp_ns_ = std::max(now, stamp_ns_);
  if (history_.back().stamp_ns == stamp_ns_) history_.pop_back();
  history_.push_back({stamp_ns_, positions_, velocities_});
  if (history_.size() > kHistory) history_.pop_front();
}

absl::StatusOr<JointSnapshot> JointStateStore::At(int64_t stamp_ns) const {
  MutexLock lock(&mutex_);
  if (stamp_ns < history_.front().stamp_ns) {
    return absl::OutOfRangeError(absl::StrCat("time ", stamp_ns, " ns is ",
                                              (history_.front().stamp_ns - stamp_ns) * 1e-9,
                                              " s before the oldest kept joint state"));
  }
  const auto after = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                                      [](int64_t t, const Written& w) { return t < w.stamp_ns; });
  if (after == history_.end()) {
    const Written& last = history_.back();
    return JointSnapshot{names_, last.positions, last.velocities, stamp_ns};
  }
  const Written& b = *after;
  const Written& a = *(after - 1);
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  const double s = span > 0 ? static_cast<double>(stamp_ns - a.stamp_ns) / span : 1.0;
  return JointSnapshot{names_, a.positions + s * (b.positions - a.positions),
                       a.velocities + s * (b.velocities - a.velocities), stamp_ns};
}

void MotionGate::Stop(const std::string& reason) {
  MutexLock lock(&mutex_);
  stopped_ = true;
  reason_ = reason.empty() ? "no reason given" : reason;
}

void MotionGate::Resume() {
  MutexLock lock(&mutex_);
  stopped_ = false;
  reason_.clear();
}

bool MotionGate::stopped() const {
  MutexLock lock(&mutex_);
  return stopped_;
}

absl::Status MotionGate::CheckMotionAllowed() const {
  MutexLock lock(&mutex_);
  if (!stopped_) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrCat("motion is stopped (", reason_, "); call Resume before moving"));
}

}  // namespace designate::hardware
