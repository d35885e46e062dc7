#include "benchmarks/kdl_chain.h"

#include <kdl/frames.hpp>
#include <kdl/segment.hpp>

#include "absl/strings/str_cat.h"

namespace designate::benchmarks {
namespace {

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

}  // namespace

absl::StatusOr<KDL::Chain> ToKdlChain(const robot_model::RobotModel& model,
                                      const robot_model::KinematicChain& chain) {
  KDL::Chain kdl;
  for (int j : chain.joints) {
    const robot_model::Joint& joint = model.joint(j);
    const KDL::Frame X_PJ = ToKdl(joint.X_PJ);
    if (joint.type == robot_model::JointType::kFixed) {
      kdl.addSegment(KDL::Segment(joint.name, KDL::Joint(joint.name, KDL::Joint::None), X_PJ));
      continue;
    }
    if (joint.type == robot_model::JointType::kPrismatic || joint.mimic) {
      return absl::UnimplementedError(absl::StrCat("joint '", joint.name, "' is not converted"));
    }
    // A revolute joint about the axis expressed in the parent frame, through the joint origin,
    // followed by the joint origin: together X_PJ * Rot(axis_J, q), as in the URDF.
    const KDL::Vector axis_P =
        X_PJ.M * KDL::Vector(joint.axis_J.x(), joint.axis_J.y(), joint.axis_J.z());
    kdl.addSegment(KDL::Segment(joint.name,
                                KDL::Joint(joint.name, X_PJ.p, axis_P, KDL::Joint::RotAxis), X_PJ));
  }
  return kdl;
}

}  // namespace designate::benchmarks
