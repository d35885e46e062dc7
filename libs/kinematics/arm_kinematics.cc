#include "libs/kinematics/arm_kinematics.h"

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "libs/geometry/angles.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::kinematics {
namespace {

using robot_model::Joint;
using robot_model::JointType;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

absl::StatusOr<ArmKinematics> ArmKinematics::Create(const robot_model::RobotModel& model,
                                                    const robot_model::KinematicChain& chain,
                                                    const Eigen::Isometry3d& X_TipTool) {
  if (!geometry::IsFinite(X_TipTool)) {
    return absl::InvalidArgumentError("tool offset X_TipTool is not finite");
  }
  ArmKinematics arm;
  arm.X_TipTool_ = X_TipTool;
  std::unordered_map<int, int> q_index_of_joint;
  std::vector<double> lower, upper, velocity;
  for (int j : chain.joints) {
    const Joint& joint = model.joint(j);
    Element element{joint.X_PJ, joint.type, joint.axis_J, -1, 1.0, 0.0};
    element.origin_rotates = !joint.X_PJ.linear().isIdentity(0.0);
    for (int axis = 0; axis < 3; ++axis) {  // exactly: the other two components are zero.
      const int second = (axis + 1) % 3, third = (axis + 2) % 3;
      if (std::abs(joint.axis_J[axis]) == 1.0 && joint.axis_J[second] == 0.0 &&
          joint.axis_J[third] == 0.0) {
        element.principal_axis = axis;
        element.axis_sign = joint.axis_J[axis] > 0 ? 1.0 : -1.0;
      }
    }
    if (joint.is_movable() && !joint.mimic) {
      element.q_index = arm.num_joints();
      q_index_of_joint[j] = element.q_index;
      arm.joint_names_.push_back(joint.name);
      arm.kinds_.push_back(joint.type == JointType::kPrismatic    ? Kind::kPrismatic
                           : joint.type == JointType::kContinuous ? Kind::kContinuous
                                                                  : Kind::kRevolute);
      lower.push_back(joint.limits.lower);
      upper.push_back(joint.limits.upper);
      velocity.push_back(joint.limits.velocity);
    } else if (joint.mimic) {
      auto source = q_index_of_joint.find(joint.mimic->source_joint);
      if (source == q_index_of_joint.end()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "mimic joint '", joint.name, "' follows '", model.joint(joint.mimic->source_joint).name,
            "', which is not an earlier joint of the arm chain"));
      }
      element.q_index = source->second;
      arm.has_mimic_joints_ = true;
      element.multiplier = joint.mimic->multiplier;
      element.offset = joint.mimic->offset;
    }
    arm.elements_.push_back(element);
  }
  if (arm.num_joints() == 0) {
    return absl::InvalidArgumentError("the arm chain has no actuated joint");
  }
  arm.lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), lower.size());
  arm.upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), upper.size());
  arm.velocity_ = Eigen::Map<Eigen::VectorXd>(velocity.data(), velocity.size());
  return arm;
}

template <bool kWithJacobian>
void ArmKinematics::Evaluate(const Eigen::VectorXd& q, Eigen::Isometry3d* X_BTool,
                             Jacobian* J) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // Joint axes and origins in B, kept to form the Jacobian once the tool point is known.
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes, origins;
  if constexpr (kWithJacobian) {
    axes.resize(3, elements_.size());
    origins.resize(3, elements_.size());
  }
  for (size_t e = 0; e < elements_.size(); ++e) {
    const Element& element = elements_[e];
    if (element.origin_rotates) {
      X = X * element.X_PJ;
    } else {
      X.translation() += X.linear() * element.X_PJ.translation();
    }
    if (element.q_index < 0) continue;
    const double value = element.multiplier * q[element.q_index] + element.offset;
    if constexpr (kWithJacobian) {
      axes.col(e) = X.linear() * element.axis_J;
      origins.col(e) = X.translation();
    }
    if (element.type == JointType::kPrismatic) {
      X.translation() += X.linear() * (value * element.axis_J);
    } else if (element.principal_axis >= 0) {
      // R * Rot_i(angle): columns j and k (the axes after i) turn within their plane.
      const double angle = element.axis_sign * value;
      const double c = std::cos(angle), s = std::sin(angle);
      const int j = (element.principal_axis + 1) % 3, k = (element.principal_axis + 2) % 3;
      const Eigen::Vector3d column_j = X.linear().col(j), column_k = X.linear().col(k);
      X.linear().col(j) = c * column_j + s * column_k;
      X.linear().col(k) = c * column_k - s * column_j;
    } else {
      X.linear() = X.linear() * Eigen::AngleAxisd(value, element.axis_J).toRotationMatrix();
    }
  }
  *X_BTool = X * X_TipTool_;
  if constexpr (kWithJacobian) {
    J->setZero(6, num_joints());
    const Eigen::Vector3d p_tool = X_BTool->translation();
    for (size_t e = 0; e < elements_.size(); ++e) {
      const Element& element = elements_[e];
      if (element.q_index < 0) continue;
      const Eigen::Vector3d w = axes.col(e);
      if (element.type == JointType::kPrismatic) {
        J->col(element.q_index).head<3>() += element.multiplier * w;
      } else {
        J->col(element.q_index).head<3>() += element.multiplier * w.cross(p_tool - origins.col(e));
        J->col(element.q_index).tail<3>() += element.multiplier * w;
      }
    }
  }
}

Eigen::Isometry3d ArmKinematics::CalcToolPose(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d X_BTool;
  Evaluate<false>(q, &X_BTool, nullptr);
  return X_BTool;
}

void ArmKinematics::CalcToolPoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_BTool,
                                            Jacobian* J) const {
  Evaluate<true>(q, X_BTool, J);
}

Eigen::VectorXd ArmKinematics::RandomPositions(std::mt19937& rng) const {
  Eigen::VectorXd q(num_joints());
  for (int i = 0; i < q.size(); ++i) {
    const double lo = std::isfinite(lower_[i]) ? lower_[i] : -std::numbers::pi;
    const double hi = std::isfinite(upper_[i]) ? upper_[i] : std::numbers::pi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

bool ArmKinematics::WithinLimits(const Eigen::VectorXd& q, double tolerance) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (q[i] < lower_[i] - tolerance || q[i] > upper_[i] + tolerance) return false;
  }
  return true;
}

double ArmKinematics::Distance(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) const {
  double sum = 0.0;
  for (int i = 0; i < num_joints(); ++i) {
    const double f = is_continuous(i) ? geometry::ShortestAngularDisplacement(q_from[i], q_to[i])
                                      : q_to[i] - q_from[i];
    sum += f * f;
  }
  return std::sqrt(sum);
}

Eigen::VectorXd ArmKinematics::NearestEquivalent(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& q_reference) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < num_joints(); ++i) {
    if (is_prismatic(i)) continue;
    if (is_continuous(i)) {
      out[i] = q_reference[i] + geometry::ShortestAngularDisplacement(q_reference[i], q[i]);
      continue;
    }
    // Whole turns k with lower <= q + 2 pi k <= upper; the one nearest the reference.
    const double k_min = std::ceil((lower_[i] - q[i]) / kTwoPi - 1e-12);
    const double k_max = std::floor((upper_[i] - q[i]) / kTwoPi + 1e-12);
    if (k_min > k_max) continue;  // outside the limits whatever the turn; left for the caller.
    const double k_best = std::clamp(std::round((q_reference[i] - q[i]) / kTwoPi), k_min, k_max);
    out[i] = q[i] + kTwoPi * k_best;
  }
  return out;
}

bool ArmKinematics::SameConfiguration(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                                      double tolerance) const {
  for (int i = 0; i < num_joints(); ++i) {
    const double difference =
        is_prismatic(i) ? q_b[i] - q_a[i] : geometry::ShortestAngularDisplacement(q_a[i], q_b[i]);
    if (std::abs(difference) > tolerance) return false;
  }
  return true;
}

}  // namespace designate::kinematics
