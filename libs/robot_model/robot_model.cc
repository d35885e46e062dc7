#include "libs/robot_model/robot_model.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "libs/common/check.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::robot_model {
namespace {

using geometry::IsFinite;

/// A length or joint value beyond this (m or rad) is refused: no robot is that large, and the
/// squares and products of such values overflow or lose all precision.
constexpr double kMaxMagnitude = 1e4;

absl::Status CheckShapeValues(const Link& link, const CollisionShape& shape) {
  const bool finite = IsFinite(shape.X_LG) && shape.box_size.allFinite() &&
                      std::isfinite(shape.radius) && std::isfinite(shape.length) &&
                      shape.mesh_scale.allFinite();
  if (!finite) {
    return absl::InvalidArgumentError(
        absl::StrCat("link '", link.name, "': a collision shape has a value that is not finite"));
  }
  // Zero is a placeholder some URDFs carry (a shape of no extent collides with nothing).
  auto in_range = [](double v) { return v >= 0 && v <= kMaxMagnitude; };
  bool sizes_ok = true;
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      sizes_ok = in_range(shape.box_size.x()) && in_range(shape.box_size.y()) &&
                 in_range(shape.box_size.z());
      break;
    case CollisionShape::Kind::kCylinder:
      sizes_ok = in_range(shape.radius) && in_range(shape.length);
      break;
    case CollisionShape::Kind::kSphere:
      sizes_ok = in_range(shape.radius);
      break;
    case CollisionShape::Kind::kMesh:
      sizes_ok = shape.mesh_scale.cwiseAbs().maxCoeff() <= kMaxMagnitude;
      break;
  }
  if (!sizes_ok || shape.X_LG.translation().cwiseAbs().maxCoeff() > kMaxMagnitude) {
    return absl::InvalidArgumentError(absl::StrCat(
        "link '", link.name, "': a collision shape's size (box ", shape.box_size.x(), " ",
        shape.box_size.y(), " ", shape.box_size.z(), ", radius ", shape.radius, ", length ",
        shape.length, ") or origin is not within [0, ", kMaxMagnitude, "] m"));
  }
  return absl::OkStatus();
}

absl::Status CheckJointValues(const Joint& joint) {
  if (!IsFinite(joint.X_PJ)) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint '", joint.name, "': origin is not finite"));
  }
  if (joint.X_PJ.translation().cwiseAbs().maxCoeff() > kMaxMagnitude) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint '", joint.name, "': origin (", joint.X_PJ.translation().x(), ", ",
                     joint.X_PJ.translation().y(), ", ", joint.X_PJ.translation().z(),
                     ") is beyond +-", kMaxMagnitude, " m"));
  }
  // urdfdom leaves a fixed joint's axis zero; only movable joints need one.
  if (joint.is_movable() && (!joint.axis_J.allFinite() || joint.axis_J.norm() < 1e-12)) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint '", joint.name, "': axis must be finite and non-zero, got (",
                     joint.axis_J.x(), ", ", joint.axis_J.y(), ", ", joint.axis_J.z(), ")"));
  }
  const JointLimits& lim = joint.limits;
  if (std::isnan(lim.lower) || std::isnan(lim.upper) || std::isnan(lim.velocity) ||
      std::isnan(lim.effort)) {
    return absl::InvalidArgumentError(absl::StrCat("joint '", joint.name, "': limit is NaN"));
  }
  const bool bounded = joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic;
  auto too_large = [](double v) { return std::isfinite(v) && std::abs(v) > kMaxMagnitude; };
  if (bounded && (too_large(lim.lower) || too_large(lim.upper))) {
    return absl::InvalidArgumentError(absl::StrCat("joint '", joint.name, "': limits [", lim.lower,
                                                   ", ", lim.upper, "] are beyond +-",
                                                   kMaxMagnitude, " (use a continuous joint)"));
  }
  if (lim.lower > lim.upper) {
    return absl::InvalidArgumentError(absl::StrCat("joint '", joint.name, "': lower limit ",
                                                   lim.lower, " exceeds upper limit ", lim.upper));
  }
  if (joint.mimic &&
      (!std::isfinite(joint.mimic->multiplier) || !std::isfinite(joint.mimic->offset))) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint '", joint.name, "': mimic multiplier or offset is not finite"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::string_view JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

absl::StatusOr<RobotModel> RobotModel::Create(std::string name, std::vector<Link> links,
                                              std::vector<Joint> joints) {
  RobotModel model;
  model.name_ = std::move(name);
  model.links_ = std::move(links);
  model.joints_ = std::move(joints);
  if (model.links_.empty()) {
    return absl::InvalidArgumentError("robot has no links (no root link)");
  }
  if (absl::Status s = model.Index(); !s.ok()) return s;
  if (absl::Status s = model.CheckValues(); !s.ok()) return s;
  for (Joint& joint : model.joints_) {
    joint.axis_J = joint.is_movable() ? joint.axis_J.normalized() : Eigen::Vector3d::UnitX();
  }
  if (absl::Status s = model.CheckTree(); !s.ok()) return s;
  if (absl::Status s = model.CheckMimics(); !s.ok()) return s;
  model.OrderTopologically();
  return model;
}

absl::Status RobotModel::Index() {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    links_[i].parent_joint = -1;
    links_[i].child_joints.clear();
    if (!link_index_.emplace(links_[i].name, i).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("link '", links_[i].name, "' is declared twice"));
    }
  }
  const int num_links = static_cast<int>(links_.size());
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
    Joint& joint = joints_[j];
    if (!joint_index_.emplace(joint.name, j).second) {
      return absl::InvalidArgumentError(absl::StrCat("joint '", joint.name, "' is declared twice"));
    }
    if (joint.parent_link < 0 || joint.parent_link >= num_links || joint.child_link < 0 ||
        joint.child_link >= num_links) {
      return absl::InvalidArgumentError(absl::StrCat(
          "joint '", joint.name, "' names a parent or child link that does not exist"));
    }
    Link& child = links_[joint.child_link];
    if (child.parent_joint >= 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "link '", child.name, "' is the child of two joints: '", joints_[child.parent_joint].name,
          "' and '", joint.name, "' (the joints do not form a tree)"));
    }
    child.parent_joint = j;
    links_[joint.parent_link].child_joints.push_back(j);
    if (joint.type == JointType::kContinuous || joint.type == JointType::kFixed) {
      // Only revolute and prismatic joints have position limits (URDF ignores them elsewhere).
      joint.limits.lower = -std::numeric_limits<double>::infinity();
      joint.limits.upper = std::numeric_limits<double>::infinity();
    }
  }
  return absl::OkStatus();
}

absl::Status RobotModel::CheckValues() const {
  for (const Joint& joint : joints_) {
    if (absl::Status s = CheckJointValues(joint); !s.ok()) return s;
  }
  for (const Link& link : links_) {
    for (const CollisionShape& shape : link.collisions) {
      if (absl::Status s = CheckShapeValues(link, shape); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status RobotModel::CheckTree() const {
  std::vector<std::string> roots;
  int root = -1;
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    if (links_[i].parent_joint < 0) {
      roots.push_back(links_[i].name);
      root = i;
    }
  }
  if (roots.empty()) {
    return absl::InvalidArgumentError(
        "no root link: every link is the child of a joint, so the joints form a cycle");
  }
  if (roots.size() > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("more than one root link: ", absl::StrJoin(roots, ", "),
                     " (every link but one must be the child of a joint)"));
  }
  // With one root and at most one parent per link, a link not reachable from the root lies on a
  // cycle.
  std::vector<bool> reached(links_.size(), false);
  std::vector<int> stack = {root};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    reached[l] = true;
    for (int j : links_[l].child_joints) stack.push_back(joints_[j].child_link);
  }
  std::vector<std::string> on_cycle;
  for (size_t i = 0; i < links_.size(); ++i) {
    if (!reached[i]) on_cycle.push_back(links_[i].name);
  }
  if (!on_cycle.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the joints form a cycle through links ", absl::StrJoin(on_cycle, ", ")));
  }
  return absl::OkStatus();
}

absl::Status RobotModel::CheckMimics() const {
  const int num_joints = static_cast<int>(joints_.size());
  for (const Joint& joint : joints_) {
    if (!joint.mimic) continue;
    int source = joint.mimic->source_joint;
    for (int steps = 0;; ++steps) {
      if (source < 0 || source >= num_joints) {
        return absl::InvalidArgumentError(
            absl::StrCat("joint '", joint.name, "' mimics a joint that does not exist"));
      }
      if (!joints_[source].is_movable()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "joint '", joint.name, "' mimics fixed joint '", joints_[source].name, "'"));
      }
      if (!joints_[source].mimic) break;
      if (steps > num_joints) {
        return absl::InvalidArgumentError(
            absl::StrCat("joint '", joint.name, "' is part of a cycle of mimic joints"));
      }
      source = joints_[source].mimic->source_joint;
    }
  }
  return absl::OkStatus();
}

void RobotModel::OrderTopologically() {
  root_link_ = 0;
  while (links_[root_link_].parent_joint >= 0) ++root_link_;
  // Depth-first from the root: a serial chain's joints come out base to tip, and each branch of a
  // tree (a hand's fingers) stays together.
  std::vector<int> order;
  std::vector<int> stack(links_[root_link_].child_joints.rbegin(),
                         links_[root_link_].child_joints.rend());
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const auto& children = links_[joints_[j].child_link].child_joints;
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  for (int j : order) {
    Joint& joint = joints_[j];
    if (joint.is_movable() && !joint.mimic) {
      joint.position_index = static_cast<int>(position_joints_.size());
      position_joints_.push_back(j);
    }
  }
  topological_joints_ = std::move(order);
}

absl::StatusOr<int> RobotModel::FindLink(absl::string_view name) const {
  auto it = link_index_.find(std::string(name));
  if (it == link_index_.end()) {
    return absl::NotFoundError(absl::StrCat("robot '", name_, "' has no link '", name, "'"));
  }
  return it->second;
}

absl::StatusOr<int> RobotModel::FindJoint(absl::string_view name) const {
  auto it = joint_index_.find(std::string(name));
  if (it == joint_index_.end()) {
    return absl::NotFoundError(absl::StrCat("robot '", name_, "' has no joint '", name, "'"));
  }
  return it->second;
}

std::vector<std::string> RobotModel::PositionNames() const {
  std::vector<std::string> names;
  names.reserve(position_joints_.size());
  for (int j : position_joints_) names.push_back(joints_[j].name);
  return names;
}

Eigen::VectorXd RobotModel::DefaultPositions() const {
  Eigen::VectorXd q(num_positions());
  for (int i = 0; i < num_positions(); ++i) {
    const JointLimits& lim = joints_[position_joints_[i]].limits;
    q[i] = std::clamp(0.0, lim.lower, lim.upper);
  }
  return q;
}

absl::Status RobotModel::ValidatePositions(const Eigen::VectorXd& q) const {
  if (q.size() != num_positions()) {
    return absl::InvalidArgumentError(absl::StrCat("robot '", name_, "' has ", num_positions(),
                                                   " actuated joints, got ", q.size(),
                                                   " positions"));
  }
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      return absl::InvalidArgumentError(absl::StrCat(
          "position of joint '", joints_[position_joints_[i]].name, "' is not finite: ", q[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status RobotModel::SetNamedPositions(const std::vector<std::string>& names,
                                           const std::vector<double>& values,
                                           Eigen::VectorXd* q) const {
  if (names.size() != values.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(names.size(), " joint names but ", values.size(), " positions"));
  }
  Eigen::VectorXd updated = *q;
  for (size_t i = 0; i < names.size(); ++i) {
    absl::StatusOr<int> j = FindJoint(names[i]);
    if (!j.ok()) return j.status();
    const Joint& joint = joints_[*j];
    if (joint.position_index < 0) {
      return absl::InvalidArgumentError(absl::StrCat("joint '", joint.name, "' is ",
                                                     joint.mimic ? "a mimic joint" : "fixed",
                                                     " and takes no position"));
    }
    if (!std::isfinite(values[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("position of joint '", joint.name, "' is not finite: ", values[i]));
    }
    updated[joint.position_index] = values[i];
  }
  *q = std::move(updated);
  return absl::OkStatus();
}

double RobotModel::JointPosition(int joint_index, const Eigen::VectorXd& q) const {
  DESIGNATE_CHECK(joint_index >= 0 && joint_index < static_cast<int>(joints_.size()),
                  "no such joint index");
  const Joint& joint = joints_[joint_index];
  if (!joint.is_movable()) return 0.0;
  if (joint.mimic) {
    return joint.mimic->multiplier * JointPosition(joint.mimic->source_joint, q) +
           joint.mimic->offset;
  }
  return q[joint.position_index];
}

Eigen::Isometry3d RobotModel::CalcJointTransform(int joint_index, const Eigen::VectorXd& q) const {
  const Joint& joint = joints_[joint_index];
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::kFixed:
      break;
    case JointType::kRevolute:
    case JointType::kContinuous:
      X_JC.linear() =
          Eigen::AngleAxisd(JointPosition(joint_index, q), joint.axis_J).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X_JC.translation() = JointPosition(joint_index, q) * joint.axis_J;
      break;
  }
  return geometry::Compose(joint.X_PJ, X_JC);
}

std::vector<Eigen::Isometry3d> RobotModel::CalcLinkPoses(const Eigen::VectorXd& q) const {
  DESIGNATE_CHECK(q.size() == num_positions(), "q must have num_positions() entries");
  std::vector<Eigen::Isometry3d> X_RL(links_.size(), Eigen::Isometry3d::Identity());
  for (int j : topological_joints_) {
    const Joint& joint = joints_[j];
    X_RL[joint.child_link] = geometry::Compose(X_RL[joint.parent_link], CalcJointTransform(j, q));
  }
  return X_RL;
}

Eigen::Isometry3d RobotModel::CalcLinkPose(int link_index, const Eigen::VectorXd& q) const {
  DESIGNATE_CHECK(link_index >= 0 && link_index < static_cast<int>(links_.size()),
                  "no such link index");
  DESIGNATE_CHECK(q.size() == num_positions(), "q must have num_positions() entries");
  Eigen::Isometry3d X_RL = Eigen::Isometry3d::Identity();
  for (int j : JointsFromRoot(link_index)) X_RL = X_RL * CalcJointTransform(j, q);
  return X_RL;
}

Eigen::Isometry3d RobotModel::CalcRelativePose(int link_a, int link_b,
                                               const Eigen::VectorXd& q) const {
  return CalcLinkPose(link_a, q).inverse() * CalcLinkPose(link_b, q);
}

std::vector<int> RobotModel::JointsFromRoot(int link_index) const {
  std::vector<int> joints;
  for (int j = links_[link_index].parent_joint; j >= 0;
       j = links_[joints_[j].parent_link].parent_joint) {
    joints.push_back(j);
  }
  std::reverse(joints.begin(), joints.end());
  return joints;
}

}  // namespace designate::robot_model
