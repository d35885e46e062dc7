// The gateway's mobile base RPCs: GetBaseState, DriveBase, DriveBaseVelocity, and the base's part
// of the robot description.
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "proto/wire/status.h"
#include "services/hardware_gateway/gateway_service.h"

namespace designate::gateway_service {
namespace {

void ToProto(const hardware::BaseState& state, v1::BaseState* out) {
  out->set_stamp_ns(state.stamp_ns);
  out->mutable_pose()->set_x(state.pose.x);
  out->mutable_pose()->set_y(state.pose.y);
  out->mutable_pose()->set_yaw(state.pose.yaw);
  out->set_forward_mps(state.forward_mps);
  out->set_yaw_rate_rps(state.yaw_rate_rps);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out->add_covariance(state.covariance(r, c));
  out->set_moving(state.moving);
}

grpc::Status NoBase() {
  return wire::ToGrpcStatus(absl::NotFoundError("this rig has no mobile base"));
}

}  // namespace

void HardwareGatewayService::FillBaseInfo(v1::RobotDescription* description) const {
  const hardware::MobileBase* base = rig_->base();
  if (base == nullptr) return;
  v1::MobileBaseInfo* info = description->mutable_base();
  info->set_id(base->id());
  info->set_odom_frame(base->odom_frame());
  info->set_base_link(base->base_link());
  for (const std::string& name : base->joint_names()) info->add_joint_names(name);
  for (const Eigen::Vector2d& corner : base->footprint()) {
    v1::Point2D* point = info->add_footprint();
    point->set_x(corner.x());
    point->set_y(corner.y());
  }
  const hardware::BaseLimits& limits = base->limits();
  info->set_max_speed_mps(limits.max_speed_mps);
  info->set_max_yaw_rate_rps(limits.max_yaw_rate_rps);
  info->set_max_acceleration_mps2(limits.max_acceleration_mps2);
  info->set_max_yaw_acceleration_rps2(limits.max_yaw_acceleration_rps2);
  info->set_control_period_s(base->control_period_s());
  info->set_watchdog_s(base->watchdog_s());
  info->set_max_drive_m(base->max_drive_m());
}

grpc::Status HardwareGatewayService::GetBaseState(grpc::ServerContext*,
                                                  const v1::GetBaseStateRequest*,
                                                  v1::BaseState* response) {
  if (rig_->base() == nullptr) return NoBase();
  ToProto(rig_->base()->State(), response);
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::DriveBase(grpc::ServerContext* context,
                                               const v1::DriveBaseRequest* request,
                                               grpc::ServerWriter<v1::BaseProgress>* writer) {
  hardware::MobileBase* base = rig_->base();
  if (base == nullptr) return NoBase();
  const hardware::Pose2d goal{request->goal().x(), request->goal().y(), request->goal().yaw()};
  // docs/limits.md: a goal is within 1e4 m and 1e4 rad (any heading, turned the short way), so
  // that no driver reduces an absurd angle to a heading nobody asked for.
  constexpr double kMaxGoal = 1e4;
  for (const auto& [field, value] : {std::pair{"goal.x", goal.x}, std::pair{"goal.y", goal.y},
                                     std::pair{"goal.yaw", goal.yaw}}) {
    if (!std::isfinite(value) || std::abs(value) > kMaxGoal) {
      return wire::ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat(field, " must be finite and within +-1e4, got ", value)));
    }
  }
  // Every control period: progress to the client, and a stop once it has gone (the watchdog).
  const auto tick = [&](double fraction, const hardware::BaseState& state) {
    if (context->IsCancelled()) return false;
    v1::BaseProgress progress;
    progress.set_fraction(fraction);
    ToProto(state, progress.mutable_state());
    return writer->Write(progress);
  };
  absl::StatusOr<double> driven = base->DriveTo(goal, tick);
  if (!driven.ok()) return wire::ToGrpcStatus(driven.status());
  v1::BaseProgress last;
  last.set_fraction(1.0);
  last.set_done(true);
  ToProto(base->State(), last.mutable_state());
  writer->Write(last);
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::DriveBaseVelocity(grpc::ServerContext* context,
                                                       const v1::DriveBaseVelocityRequest* request,
                                                       v1::BaseState* response) {
  hardware::MobileBase* base = rig_->base();
  if (base == nullptr) return NoBase();
  absl::StatusOr<double> driven = base->DriveVelocity(
      request->forward_mps(), request->yaw_rate_rps(), request->duration_s(),
      [&](double, const hardware::BaseState&) { return !context->IsCancelled(); });
  if (!driven.ok()) return wire::ToGrpcStatus(driven.status());
  ToProto(base->State(), response);
  return grpc::Status::OK;
}

}  // namespace designate::gateway_service
