#include "client/cli/kinematics_commands.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "designate/v1/kinematics.grpc.pb.h"

namespace designate::cli {
namespace {

using v1::Kinematics;

void PrintWorkspace(const v1::Workspace& workspace) {
  const auto& c = workspace.sphere().center();
  std::printf("workspace sphere in %s: centre (%g, %g, %g) m, radius %g m, lowest joint %s\n",
              workspace.frame_id().c_str(), c.x(), c.y(), c.z(), workspace.sphere().radius(),
              workspace.lowest_joint().c_str());
}

void PrintJoints(const char* label, const v1::JointState& state) {
  std::printf("%s", label);
  for (int i = 0; i < state.position_size(); ++i)
    std::printf(" %s=%.4f", state.name(i).c_str(), state.position(i));
  std::printf("\n");
}

struct LoadFlags {
  std::string urdf, base, tip;
  double aim_height_m = 0.0;
};

int RunLoadRobot(const Common& common, const LoadFlags& flags) {
  std::ifstream file(flags.urdf);
  if (!file) return Fail("cannot read URDF file '" + flags.urdf + "'");
  std::ostringstream text;
  text << file.rdbuf();
  v1::LoadRobotRequest request;
  request.set_urdf(text.str());
  request.set_base_link(flags.base);
  request.set_tip_link(flags.tip);
  request.mutable_end_effector()->set_pitch_method(v1::EndEffectorDescription::AIMING_POINT);
  request.mutable_end_effector()->set_pitch_value(flags.aim_height_m);
  v1::LoadRobotResponse response;
  grpc::ClientContext context;
  common.SetDeadline(&context);
  grpc::Status status =
      Kinematics::NewStub(common.Channel())->LoadRobot(&context, request, &response);
  if (!status.ok()) return Fail(status, "LoadRobot");
  std::printf("loaded %s (%u links); arm joints:", response.robot_name().c_str(),
              response.link_count());
  for (const std::string& joint : response.joint_names()) std::printf(" %s", joint.c_str());
  std::printf("\n");
  PrintWorkspace(response.workspace());
  return 0;
}

int RunWorkspace(const Common& common) {
  v1::Workspace response;
  grpc::ClientContext context;
  common.SetDeadline(&context);
  grpc::Status status = Kinematics::NewStub(common.Channel())
                            ->GetWorkspace(&context, v1::GetWorkspaceRequest(), &response);
  if (!status.ok()) return Fail(status, "GetWorkspace");
  PrintWorkspace(response);
  return 0;
}

struct ReachFlags {
  std::vector<double> poi;      // x, y, z in the arm base frame, m.
  std::vector<double> current;  // arm joints, base to tip.
};

/// Goal pose, IK and a collision-checked path from the current joints to the nearest solution.
int RunReach(const Common& common, const ReachFlags& flags) {
  auto stub = Kinematics::NewStub(common.Channel());
  v1::Workspace workspace;
  {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    grpc::Status status = stub->GetWorkspace(&context, v1::GetWorkspaceRequest(), &workspace);
    if (!status.ok()) return Fail(status, "GetWorkspace");
  }
  if (flags.current.size() != static_cast<size_t>(workspace.joint_names_size())) {
    return Fail("--current needs " + std::to_string(workspace.joint_names_size()) +
                " values, one per arm joint, base to tip");
  }
  v1::JointState current;
  for (int i = 0; i < workspace.joint_names_size(); ++i) {
    current.add_name(workspace.joint_names(i));
    current.add_position(flags.current[i]);
  }
  v1::SolveIkRequest ik;
  ik.mutable_poi()->set_x(flags.poi[0]);
  ik.mutable_poi()->set_y(flags.poi[1]);
  ik.mutable_poi()->set_z(flags.poi[2]);
  *ik.mutable_current() = current;
  v1::SolveIkResponse solutions;
  {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    grpc::Status status = stub->SolveIk(&context, ik, &solutions);
    if (!status.ok()) return Fail(status, "SolveIk");
  }
  const auto& goal = solutions.goal().position();
  std::printf("goal (tool point) at (%.4f, %.4f, %.4f) m; IK %s: %d solutions, nearest %.3f away\n",
              goal.x(), goal.y(), goal.z(), solutions.mode_used().c_str(),
              solutions.solutions_size(), solutions.distances(0));
  PrintJoints("nearest:", solutions.solutions(0));
  v1::PlanPathRequest plan;
  *plan.mutable_start() = current;
  *plan.mutable_goal() = solutions.solutions(0);
  v1::PlanPathResponse path;
  grpc::ClientContext context;
  common.SetDeadline(&context);
  grpc::Status status = stub->PlanPath(&context, plan, &path);
  if (!status.ok()) return Fail(status, "PlanPath");
  if (path.outcome() != v1::PlanPathResponse::EXACT) {
    std::fprintf(stderr, "PlanPath: no path (%s): %s\n",
                 v1::PlanPathResponse::Outcome_Name(path.outcome()).c_str(),
                 path.message().c_str());
    return 1;
  }
  const auto& points = path.trajectory().points();
  std::printf("path: %d trajectory points, %.2f s within the joints' limits, planned in %.3f s\n",
              points.size(), points.empty() ? 0.0 : points.rbegin()->time_from_start_ns() * 1e-9,
              path.planning_time_s());
  return 0;
}

}  // namespace

void AddKinematicsCommands(CLI::App& app, const Common& common, int* result) {
  static LoadFlags load_flags;
  CLI::App* load = app.add_subcommand("load-robot", "load a URDF into the kinematics service");
  load->add_option("--urdf", load_flags.urdf, "URDF file")->required();
  load->add_option("--tip", load_flags.tip, "the arm's last link")->required();
  load->add_option("--base", load_flags.base, "the arm's base link (default: the URDF's root)");
  load->add_option("--aim-height", load_flags.aim_height_m,
                   "pitch method 2: height of the aiming point on the base Z axis, m (default 0)");
  load->callback([&common, result] { *result = RunLoadRobot(common, load_flags); });

  app.add_subcommand("workspace", "the loaded arm's workspace sphere")->callback([&common, result] {
    *result = RunWorkspace(common);
  });

  static ReachFlags reach_flags;
  CLI::App* reach = app.add_subcommand(
      "reach", "goal pose, IK and a collision-checked path to a point (arm base frame)");
  reach->add_option("--poi", reach_flags.poi, "X,Y,Z in metres")
      ->required()
      ->expected(3)
      ->delimiter(',');
  reach
      ->add_option("--current", reach_flags.current,
                   "the arm's joints now, base to tip, comma separated")
      ->required()
      ->delimiter(',');
  reach->callback([&common, result] { *result = RunReach(common, reach_flags); });
}

}  // namespace designate::cli
