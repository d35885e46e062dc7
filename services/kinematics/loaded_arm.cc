#include "services/kinematics/loaded_arm.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/convert.h"

namespace designate::kinematics_service {
namespace {

absl::StatusOr<kinematics::EndEffectorSpec> ToSpec(const v1::EndEffectorDescription& description,
                                                   const std::string& tip_link) {
  if (!description.tip_link().empty() && description.tip_link() != tip_link) {
    return absl::InvalidArgumentError(
        absl::StrCat("end_effector.tip_link '", description.tip_link(), "' differs from tip_link '",
                     tip_link, "': give the tool offset in the arm's tip link"));
  }
  kinematics::EndEffectorSpec spec;
  switch (description.pitch_method()) {
    case v1::EndEffectorDescription::FIXED_PITCH:
      spec.pitch_method = kinematics::EndEffectorSpec::PitchMethod::kFixedPitch;
      break;
    case v1::EndEffectorDescription::PITCH_METHOD_UNSPECIFIED:
    case v1::EndEffectorDescription::AIMING_POINT:
      spec.pitch_method = kinematics::EndEffectorSpec::PitchMethod::kAimingPoint;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("end_effector.pitch_method ", description.pitch_method(), " is not 1 or 2"));
  }
  spec.pitch_value = description.pitch_value();
  absl::StatusOr<Eigen::Isometry3d> X_TipTool =
      wire::FromProto(description.tool_offset(), "end_effector.tool_offset");
  if (!X_TipTool.ok()) return X_TipTool.status();
  spec.X_TipTool = *X_TipTool;
  if (absl::Status s = spec.Validate(); !s.ok()) return s;
  return spec;
}

}  // namespace

absl::StatusOr<std::unique_ptr<LoadedArm>> LoadArm(const v1::LoadRobotRequest& request) {
  if (request.tip_link().empty()) {
    return absl::InvalidArgumentError("tip_link is empty: name the arm's last link");
  }
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(request.urdf());
  if (!model.ok()) return model.status();
  const std::string base_link =
      request.base_link().empty() ? model->link(model->root_link()).name : request.base_link();
  absl::StatusOr<robot_model::KinematicChain> chain =
      robot_model::GetChain(*model, base_link, request.tip_link());
  if (!chain.ok()) return chain.status();
  if (chain->movable_joints.size() > kMaxArmJoints) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the arm from '", base_link, "' to '", request.tip_link(), "' has ",
        chain->movable_joints.size(), " movable joints, over the limit of ", kMaxArmJoints));
  }
  absl::StatusOr<robot_model::WorkspaceSphere> workspace =
      robot_model::CalcWorkspaceSphere(*model, *chain);
  if (!workspace.ok()) return absl::InvalidArgumentError(workspace.status().message());
  absl::StatusOr<kinematics::EndEffectorSpec> spec =
      ToSpec(request.end_effector(), request.tip_link());
  if (!spec.ok()) return spec.status();
  absl::StatusOr<kinematics::ArmKinematics> arm =
      kinematics::ArmKinematics::Create(*model, *chain, spec->X_TipTool);
  if (!arm.ok()) return arm.status();
  kinematics::CollisionOptions collision;
  for (const v1::LinkPair& pair : request.ignored_collision_pairs()) {
    for (const std::string& link : {pair.link_a(), pair.link_b()}) {
      if (!model->HasLink(link)) {
        return absl::InvalidArgumentError(
            absl::StrCat("ignored_collision_pairs names unknown link '", link, "'"));
      }
    }
    collision.ignored_pairs.emplace_back(pair.link_a(), pair.link_b());
  }
  absl::StatusOr<std::unique_ptr<kinematics::CollisionChecker>> self_collision =
      kinematics::CollisionChecker::Create(*model, *chain, *arm, model->DefaultPositions(), {},
                                           collision);
  if (!self_collision.ok()) return self_collision.status();
  return std::make_unique<LoadedArm>(LoadedArm{*std::move(model), *std::move(chain), *workspace,
                                               *spec, kinematics::IkSolver(*std::move(arm)),
                                               *std::move(self_collision)});
}

absl::StatusOr<Eigen::VectorXd> ArmPositions(const LoadedArm& arm, const v1::JointState& state,
                                             absl::string_view field) {
  if (state.name_size() != state.position_size()) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", state.name_size(), " names but ",
                                                   state.position_size(), " positions"));
  }
  const std::vector<std::string>& names = arm.solver.arm().joint_names();
  Eigen::VectorXd q(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    int found = -1;
    for (int k = 0; k < state.name_size(); ++k) {
      if (state.name(k) == names[i]) found = k;
    }
    if (found < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, " does not give arm joint '", names[i], "'"));
    }
    q[i] = state.position(found);
    if (!std::isfinite(q[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": position of '", names[i], "' is not finite: ", q[i]));
    }
  }
  return q;
}

absl::StatusOr<Eigen::VectorXd> ModelPositions(const LoadedArm& arm, const v1::JointState& state,
                                               absl::string_view field) {
  Eigen::VectorXd q = arm.model.DefaultPositions();
  std::vector<std::string> names;
  std::vector<double> values;
  for (int k = 0; k < std::min(state.name_size(), state.position_size()); ++k) {
    absl::StatusOr<int> joint = arm.model.FindJoint(state.name(k));
    if (!joint.ok() || arm.model.joint(*joint).position_index < 0) continue;
    names.push_back(state.name(k));
    values.push_back(state.position(k));
  }
  if (absl::Status s = arm.model.SetNamedPositions(names, values, &q); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", s.message()));
  }
  return q;
}

std::chrono::steady_clock::time_point SteadyDeadline(const grpc::ServerContext& context) {
  const auto left = std::min<std::chrono::system_clock::duration>(
      context.deadline() - std::chrono::system_clock::now(), std::chrono::hours(1));
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(left);
}

}  // namespace designate::kinematics_service
