#include "libs/robot_model/transform_buffer.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/geometry/angles.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::robot_model {
namespace {

int64_t SecondsToNs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

}  // namespace

absl::Status TransformBufferOptions::Validate() const {
  if (!std::isfinite(history_s) || history_s <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("history_s must be a positive number of seconds, got ", history_s));
  }
  if (!std::isfinite(hold_latest_s) || hold_latest_s < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("hold_latest_s must be zero or more seconds, got ", hold_latest_s));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<TransformBuffer>> TransformBuffer::Create(
    RobotModel model, TransformBufferOptions options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  return std::unique_ptr<TransformBuffer>(new TransformBuffer(std::move(model), options));
}

TransformBuffer::TransformBuffer(RobotModel model, TransformBufferOptions options)
    : model_(std::move(model)), options_(options) {
  for (const Link& link : model_.links()) {
    std::optional<ParentEdge> edge;
    if (link.parent_joint >= 0) {
      const Joint& joint = model_.joint(link.parent_joint);
      edge = ParentEdge{model_.link(joint.parent_link).name, link.parent_joint, {}};
    }
    frames_.emplace(link.name, std::move(edge));
  }
}

absl::Status TransformBuffer::AddStaticTransform(absl::string_view parent, absl::string_view child,
                                                 const Eigen::Isometry3d& X_PC) {
  if (!geometry::IsFinite(X_PC)) {
    return absl::InvalidArgumentError(
        absl::StrCat("static transform '", parent, "' -> '", child, "' is not finite"));
  }
  if (parent == child) {
    return absl::InvalidArgumentError(absl::StrCat("frame '", child, "' cannot be its own parent"));
  }
  MutexLock lock(&mutex_);
  const std::string child_name(child), parent_name(parent);
  auto it = frames_.find(child_name);
  if (it != frames_.end() && it->second) {
    if (it->second->joint >= 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "frame '", child, "' is a URDF link below joint '", model_.joint(it->second->joint).name,
          "'; only new frames or the root link '", model_.link(model_.root_link()).name,
          "' can take a static parent"));
    }
    if (it->second->parent != parent_name) {
      return absl::InvalidArgumentError(absl::StrCat("frame '", child, "' already has parent '",
                                                     it->second->parent, "', not '", parent, "'"));
    }
  }
  if (frames_.contains(parent_name)) {
    for (const std::string& ancestor : AncestryLocked(parent_name)) {
      if (ancestor == child_name) {
        return absl::InvalidArgumentError(absl::StrCat("static transform '", parent, "' -> '",
                                                       child, "' would close a cycle of frames"));
      }
    }
  } else {
    frames_.emplace(parent_name, std::nullopt);
  }
  frames_[child_name] = ParentEdge{parent_name, -1, X_PC};
  return absl::OkStatus();
}

absl::Status TransformBuffer::AddJointState(int64_t stamp_ns, const std::vector<std::string>& names,
                                            const std::vector<double>& positions) {
  if (stamp_ns <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint state stamp must be positive nanoseconds, got ", stamp_ns));
  }
  MutexLock lock(&mutex_);
  if (!WouldKeepLocked(stamp_ns)) {
    // Older than anything the buffer keeps: the source's clock went back (a restarted device
    // layer, a replay started over). What is kept is on the old clock: start again from here.
    states_.clear();
  }
  auto after = states_.upper_bound(stamp_ns);
  Eigen::VectorXd q =
      after == states_.begin() ? model_.DefaultPositions() : std::prev(after)->second;
  if (absl::Status s = model_.SetNamedPositions(names, positions, &q); !s.ok()) return s;
  states_[stamp_ns] = std::move(q);
  const int64_t oldest_kept = states_.rbegin()->first - SecondsToNs(options_.history_s);
  states_.erase(states_.begin(), states_.lower_bound(oldest_kept));
  return absl::OkStatus();
}

bool TransformBuffer::WouldKeep(int64_t stamp_ns) const {
  MutexLock lock(&mutex_);
  return WouldKeepLocked(stamp_ns);
}

bool TransformBuffer::WouldKeepLocked(int64_t stamp_ns) const {
  return states_.empty() || stamp_ns >= states_.rbegin()->first - SecondsToNs(options_.history_s);
}

absl::StatusOr<Eigen::VectorXd> TransformBuffer::PositionsAt(int64_t stamp_ns) const {
  MutexLock lock(&mutex_);
  return PositionsAtLocked(stamp_ns);
}

absl::StatusOr<Eigen::VectorXd> TransformBuffer::PositionsAtLocked(int64_t stamp_ns) const {
  if (states_.empty()) {
    return absl::FailedPreconditionError("no joint state has been received yet");
  }
  const int64_t oldest = states_.begin()->first, newest = states_.rbegin()->first;
  if (stamp_ns == 0 ||
      (stamp_ns >= newest && stamp_ns <= newest + SecondsToNs(options_.hold_latest_s))) {
    return states_.rbegin()->second;
  }
  if (stamp_ns < oldest || stamp_ns > newest) {
    return absl::OutOfRangeError(absl::StrCat("time ", stamp_ns,
                                              " ns is outside the kept joint-state history [",
                                              oldest, ", ", newest, "] ns"));
  }
  auto upper = states_.lower_bound(stamp_ns);  // first state at or after t; exists.
  if (upper->first == stamp_ns) return upper->second;
  auto lower = std::prev(upper);
  const double alpha = static_cast<double>(stamp_ns - lower->first) /
                       static_cast<double>(upper->first - lower->first);
  return Interpolate(lower->second, upper->second, alpha);
}

Eigen::VectorXd TransformBuffer::Interpolate(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                             double alpha) const {
  Eigen::VectorXd q = q0;
  for (int i = 0; i < q.size(); ++i) {
    const Joint& joint = model_.joint(model_.position_joint_indices()[i]);
    const double delta = joint.type == JointType::kContinuous
                             ? geometry::ShortestAngularDisplacement(q0[i], q1[i])
                             : q1[i] - q0[i];
    q[i] = q0[i] + alpha * delta;
  }
  return q;
}

absl::StatusOr<Eigen::Isometry3d> TransformBuffer::LookupTransform(absl::string_view frame_a,
                                                                   absl::string_view frame_b,
                                                                   int64_t stamp_ns) const {
  MutexLock lock(&mutex_);
  for (absl::string_view frame : {frame_a, frame_b}) {
    if (!frames_.contains(std::string(frame))) {
      return absl::NotFoundError(absl::StrCat("unknown frame '", frame, "'"));
    }
  }
  const std::vector<std::string> up_a = AncestryLocked(std::string(frame_a));
  const std::vector<std::string> up_b = AncestryLocked(std::string(frame_b));
  auto common = std::find_first_of(up_a.begin(), up_a.end(), up_b.begin(), up_b.end());
  if (common == up_a.end()) {
    return absl::NotFoundError(absl::StrCat("frames '", frame_a, "' and '", frame_b,
                                            "' are not connected by any transform"));
  }
  const std::string& ancestor = *common;
  Eigen::VectorXd q = model_.DefaultPositions();
  if (CrossesMovableJointLocked(std::string(frame_a), ancestor) ||
      CrossesMovableJointLocked(std::string(frame_b), ancestor)) {
    absl::StatusOr<Eigen::VectorXd> at = PositionsAtLocked(stamp_ns);
    if (!at.ok()) return at.status();
    q = *std::move(at);
  }
  const Eigen::Isometry3d X_CA = PoseInAncestorLocked(std::string(frame_a), ancestor, q);
  const Eigen::Isometry3d X_CB = PoseInAncestorLocked(std::string(frame_b), ancestor, q);
  return Eigen::Isometry3d(X_CA.inverse() * X_CB);
}

std::vector<std::string> TransformBuffer::AncestryLocked(const std::string& frame) const {
  std::vector<std::string> up = {frame};
  for (const std::optional<ParentEdge>* edge = &frames_.at(frame); edge->has_value();
       edge = &frames_.at((*edge)->parent)) {
    up.push_back((*edge)->parent);
  }
  return up;
}

Eigen::Isometry3d TransformBuffer::PoseInAncestorLocked(const std::string& frame,
                                                        const std::string& ancestor,
                                                        const Eigen::VectorXd& q) const {
  Eigen::Isometry3d X_ancestor_frame = Eigen::Isometry3d::Identity();
  for (std::string f = frame; f != ancestor;) {
    const ParentEdge& edge = *frames_.at(f);
    const Eigen::Isometry3d X_PC =
        edge.joint >= 0 ? model_.CalcJointTransform(edge.joint, q) : edge.X_PC;
    X_ancestor_frame = X_PC * X_ancestor_frame;
    f = edge.parent;
  }
  return X_ancestor_frame;
}

bool TransformBuffer::CrossesMovableJointLocked(const std::string& frame,
                                                const std::string& ancestor) const {
  for (std::string f = frame; f != ancestor;) {
    const ParentEdge& edge = *frames_.at(f);
    if (edge.joint >= 0 && model_.joint(edge.joint).is_movable()) return true;
    f = edge.parent;
  }
  return false;
}

bool TransformBuffer::HasFrame(absl::string_view frame) const {
  MutexLock lock(&mutex_);
  return frames_.contains(std::string(frame));
}

std::optional<std::pair<int64_t, int64_t>> TransformBuffer::HistoryRange() const {
  MutexLock lock(&mutex_);
  if (states_.empty()) return std::nullopt;
  return std::make_pair(states_.begin()->first, states_.rbegin()->first);
}

}  // namespace designate::robot_model
