// orchestration::Kinematics over the kinematics service's stub.

#include "absl/strings/str_cat.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "services/chassis/relay_cancel.h"
#include "services/orchestrator/grpc_ports.h"

namespace designate::orchestrator_service {
namespace {

using wire::FromProto;
using wire::ToProto;

absl::Status Answer(const grpc::Status& status) {
  return wire::FromGrpcStatus(status, "kinematics");
}

class GrpcKinematics final : public orchestration::Kinematics {
 public:
  GrpcKinematics(v1::Kinematics::Stub* kinematics, CallTimeouts timeouts)
      : kinematics_(kinematics), timeouts_(timeouts) {}

  absl::StatusOr<Eigen::Isometry3d> ComputeGoalPose(const Eigen::Vector3d& p_BoPoi_B,
                                                    double standoff_m) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::ComputeGoalPoseRequest request;
    wire::ToProto(p_BoPoi_B, request.mutable_poi());
    request.set_standoff_m(standoff_m);
    v1::ComputeGoalPoseResponse goal;
    if (grpc::Status s = kinematics_->ComputeGoalPose(&c, request, &goal); !s.ok())
      return Answer(s);
    absl::StatusOr<Eigen::Isometry3d> X_BG = wire::FromProto(goal.goal(), "goal");
    if (!X_BG.ok())
      return absl::InternalError(
          absl::StrCat("kinematics answered a bad goal: ", X_BG.status().message()));
    return X_BG;
  }

  absl::StatusOr<orchestration::IkSolutions> SolveIk(
      const Eigen::Isometry3d& X_BG, const orchestration::JointState& current) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::SolveIkRequest request;
    wire::ToProto(X_BG, request.mutable_pose());
    request.set_mode(v1::SolveIkRequest::AUTO);
    ToProto(current, request.mutable_current());
    v1::SolveIkResponse solved;
    if (grpc::Status s = kinematics_->SolveIk(&c, request, &solved); !s.ok()) return Answer(s);
    orchestration::IkSolutions out{
        .distances = {solved.distances().begin(), solved.distances().end()},
        .mode = solved.mode_used()};
    for (const v1::JointState& q : solved.solutions()) out.solutions.push_back(FromProto(q));
    return out;
  }

  absl::StatusOr<orchestration::PathPlan> PlanPath(
      const orchestration::PathRequest& r, const orchestration::CancelFn& cancelled) override {
    grpc::ClientContext c;
    SetDeadline(&c, r.max_planning_time_s + timeouts_.plan_slack_s);
    v1::PlanPathRequest request;
    ToProto(r.start, request.mutable_start());
    ToProto(r.goal, request.mutable_goal());
    if (r.voxels != nullptr) ToProto(*r.voxels, request.mutable_voxels());
    wire::ToProto(r.allowed_zone_center_B, request.mutable_allowed_zone_center());
    request.set_allowed_zone_radius_m(r.allowed_zone_radius_m);
    request.set_max_planning_time_s(r.max_planning_time_s);
    request.set_stop_at_corners(r.stop_at_corners);
    v1::PlanPathResponse planned;
    grpc::Status s;
    {
      const chassis::RelayCancel watch(cancelled, &c,
                                       kCancelPoll);  // the planner stops within its poll.
      s = kinematics_->PlanPath(&c, request, &planned);
    }
    if (!s.ok()) return Answer(s);
    absl::StatusOr<orchestration::PlanOutcome> outcome =
        FromProto(planned.outcome(), "PlanPath outcome");
    if (!outcome.ok()) {
      return absl::InternalError(absl::StrCat("kinematics answered: ", outcome.status().message()));
    }
    return orchestration::PathPlan{.outcome = *outcome,
                                   .message = planned.message(),
                                   .trajectory = FromProto(planned.trajectory())};
  }

 private:
  v1::Kinematics::Stub* kinematics_;
  CallTimeouts timeouts_;
};

}  // namespace

std::unique_ptr<orchestration::Kinematics> MakeGrpcKinematics(v1::Kinematics::Stub* kinematics,
                                                              CallTimeouts timeouts) {
  return std::make_unique<GrpcKinematics>(kinematics, timeouts);
}

}  // namespace designate::orchestrator_service
