#include "services/hardware_gateway/gateway_service.h"

#include <chrono>
#include <filesystem>
#include <thread>

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/description_hash.h"
#include "proto/wire/enums.h"
#include "proto/wire/status.h"
#include "services/hardware_gateway/proto_convert.h"

namespace designate::gateway_service {
namespace {

v1::DeviceInfo::Kind KindOf(const std::string& kind) {
  if (kind == "camera") return v1::DeviceInfo::CAMERA;
  if (kind == "range_sensor") return v1::DeviceInfo::RANGE_SENSOR;
  if (kind == "pan_tilt") return v1::DeviceInfo::PAN_TILT;
  if (kind == "arm") return v1::DeviceInfo::ARM;
  if (kind == "base") return v1::DeviceInfo::BASE;
  return v1::DeviceInfo::KIND_UNSPECIFIED;
}

void FillCameraInfo(const hardware::Camera& camera, v1::CameraInfo* info) {
  info->mutable_header()->set_frame_id(camera.frame_id());
  wire::ToProto(camera.calibration(), info);
}

}  // namespace

HardwareGatewayService::HardwareGatewayService(std::unique_ptr<hardware::Rig> rig)
    : rig_(std::move(rig)) {}
HardwareGatewayService::~HardwareGatewayService() = default;

grpc::Status HardwareGatewayService::GetRobotDescription(
    grpc::ServerContext*, const v1::GetRobotDescriptionRequest* request,
    v1::RobotDescription* response) {
  const hardware::RigDescription& d = rig_->description();
  response->set_urdf(d.urdf);
  response->set_arm_base_link(d.arm_base_link);
  response->set_arm_tip_link(d.arm_tip_link);
  for (const std::string& name : d.arm_joint_names) response->add_arm_joint_names(name);
  for (const std::string& name : d.ptu_joint_names) response->add_ptu_joint_names(name);
  for (const hardware::DeviceEntry& entry : rig_->devices()) {
    v1::DeviceInfo* device = response->add_devices();
    device->set_id(entry.id);
    device->set_kind(KindOf(entry.kind));
    device->set_driver(entry.driver);
    device->set_frame_id(entry.frame_id);
    const absl::StatusOr<hardware::RangeSensor*> sensor =
        entry.kind == "range_sensor" ? rig_->FindRangeSensor(entry.id)
                                     : absl::NotFoundError("not a 3D sensor");
    if (sensor.ok()) {
      v1::RangeSensorInfo* info = device->mutable_range_sensor();
      info->set_id((*sensor)->id());
      info->set_kind(wire::ToProto((*sensor)->kind()));
      info->set_frame_id((*sensor)->frame_id());
      info->set_mount_link((*sensor)->mount_link());
      wire::ToProto((*sensor)->X_LS(), info->mutable_mount());
      wire::ToProto((*sensor)->view(), info->mutable_view());
    }
  }
  v1::EndEffectorDescription* ee = response->mutable_end_effector();
  ee->set_pitch_method(d.end_effector.pitch_method == 1 ? v1::EndEffectorDescription::FIXED_PITCH
                                                        : v1::EndEffectorDescription::AIMING_POINT);
  ee->set_pitch_value(d.end_effector.pitch_value);
  ee->set_tip_link(d.end_effector.tip_link);
  wire::ToProto(d.end_effector.X_TE, ee->mutable_tool_offset());
  for (const hardware::StaticTransform& t : d.static_transforms) {
    v1::TransformStamped* out = response->add_static_transforms();
    out->mutable_header()->set_frame_id(t.parent);
    out->set_child_frame_id(t.child);
    wire::ToProto(t.X_PC, out->mutable_transform());
  }
  // The ground in the arm base frame B at the current joint state, with the base where it started
  // (a planar base drives along the ground: the plane stays where it is in B).
  const robot_model::RobotModel& model = rig_->model();
  Eigen::VectorXd q = rig_->joints().Get().positions;
  for (const std::string& joint : d.base.joint_names) q[*rig_->joints().Index(joint)] = 0.0;
  const Eigen::Isometry3d X_BW = model.CalcLinkPose(*model.FindLink(d.arm_base_link), q).inverse();
  wire::ToProto(Eigen::Vector3d(X_BW * d.p_WGround_W), response->mutable_ground_point());
  wire::ToProto(Eigen::Vector3d(X_BW.linear() * d.n_Ground_W), response->mutable_ground_normal());
  FillBaseInfo(response);
  const std::string hash = wire::ContentHash(*response);
  if (request->hash_only()) response->Clear();
  response->set_content_hash(hash);
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::ListCameras(grpc::ServerContext*,
                                                 const v1::ListCamerasRequest*,
                                                 v1::ListCamerasResponse* response) {
  for (const auto& camera : rig_->cameras()) {
    v1::CameraSummary* summary = response->add_cameras();
    summary->set_id(camera->id());
    summary->set_width(camera->calibration().width);
    summary->set_height(camera->calibration().height);
    summary->set_frame_id(camera->frame_id());
  }
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::GetDiagnostics(grpc::ServerContext*,
                                                    const v1::GetDiagnosticsRequest*,
                                                    v1::GetDiagnosticsResponse* response) {
  for (const hardware::DeviceEntry& entry : rig_->devices()) {
    const hardware::DeviceHealth health = rig_->HealthOf(entry);
    v1::DeviceDiagnostics* d = response->add_devices();
    d->set_id(entry.id);
    d->set_kind(entry.kind);
    d->set_driver(entry.driver);
    switch (health.state) {
      case hardware::DeviceHealth::State::kOk:
        d->set_state(v1::DeviceDiagnostics::OK);
        break;
      case hardware::DeviceHealth::State::kDegraded:
        d->set_state(v1::DeviceDiagnostics::DEGRADED);
        break;
      case hardware::DeviceHealth::State::kDown:
        d->set_state(v1::DeviceDiagnostics::DOWN);
        break;
    }
    d->set_detail(health.detail);
    d->set_rate_hz(health.rate_hz);
    for (const auto& [name, count] : health.counters) (*d->mutable_counters())[name] = count;
    d->set_last_error(health.last_error);
    d->set_last_error_stamp_ns(health.last_error_ns);
  }
  response->set_stamp_ns(rig_->clock().NowNs());
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::GetCameraInfo(grpc::ServerContext*,
                                                   const v1::GetCameraInfoRequest* request,
                                                   v1::CameraInfo* response) {
  absl::StatusOr<hardware::Camera*> camera = rig_->FindCamera(request->camera_id());
  if (!camera.ok()) return wire::ToGrpcStatus(camera.status());
  FillCameraInfo(**camera, response);
  return grpc::Status::OK;
}

namespace {

absl::Status CaptureInto(hardware::Camera& camera, v1::Frame* frame) {
  absl::StatusOr<hardware::CameraImage> image = camera.Capture();
  if (!image.ok()) return image.status();
  frame->set_camera_id(camera.id());
  frame->set_jpeg(std::move(image->jpeg));
  frame->set_width(image->width);
  frame->set_height(image->height);
  frame->set_stamp_ns(image->stamp_ns);
  frame->set_frame_id(camera.frame_id());
  return absl::OkStatus();
}

// Waits for `until` in short steps, so a slow stream whose client left ends (and frees its thread)
// within a step rather than at its next frame.
void SleepUntilOrCancelled(const grpc::ServerContext& context,
                           std::chrono::steady_clock::time_point until) {
  constexpr auto kStep = std::chrono::milliseconds(20);
  while (!context.IsCancelled()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(until - now, kStep));
  }
}

}  // namespace

grpc::Status HardwareGatewayService::GetFrame(grpc::ServerContext*,
                                              const v1::GetFrameRequest* request,
                                              v1::Frame* response) {
  absl::StatusOr<hardware::Camera*> camera = rig_->FindCamera(request->camera_id());
  if (!camera.ok()) return wire::ToGrpcStatus(camera.status());
  return wire::ToGrpcStatus(CaptureInto(**camera, response));
}

grpc::Status HardwareGatewayService::StreamFrames(grpc::ServerContext* context,
                                                  const v1::StreamFramesRequest* request,
                                                  grpc::ServerWriter<v1::Frame>* writer) {
  absl::StatusOr<hardware::Camera*> camera = rig_->FindCamera(request->camera_id());
  if (!camera.ok()) return wire::ToGrpcStatus(camera.status());
  const double max_rate = request->max_rate_hz();
  // A floor on the rate keeps the period representable (and a stream that shows nothing for
  // hours is no stream): 0 is the camera's own rate.
  constexpr double kMinRateHz = 1e-3;
  if (!std::isfinite(max_rate) || max_rate < 0 || (max_rate > 0 && max_rate < kMinRateHz)) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
        "max_rate_hz must be 0 (the camera's rate) or at least ", kMinRateHz, ", got ", max_rate)));
  }
  const double rate =
      max_rate > 0 ? std::min(max_rate, (*camera)->rate_hz()) : (*camera)->rate_hz();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  while (!context->IsCancelled()) {
    v1::Frame frame;
    if (absl::Status s = CaptureInto(**camera, &frame); !s.ok()) return wire::ToGrpcStatus(s);
    if (!writer->Write(frame)) break;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    SleepUntilOrCancelled(*context, next);
  }
  return grpc::Status::OK;
}

void HardwareGatewayService::FillRobotState(v1::RobotState* state) const {
  ToJointState(rig_->joints().Get(), state->mutable_joints());
  state->set_stopped(rig_->gate().stopped());
  state->set_arm_moving(rig_->arm() != nullptr && rig_->arm()->moving());
  state->set_ptu_moving(rig_->pan_tilt() != nullptr && rig_->pan_tilt()->State().moving);
  state->set_base_moving(rig_->base() != nullptr && rig_->base()->State().moving);
}

grpc::Status HardwareGatewayService::GetRobotState(grpc::ServerContext*,
                                                   const v1::GetRobotStateRequest* request,
                                                   v1::RobotState* response) {
  const int64_t stamp_ns = request->stamp_ns();
  if (stamp_ns < 0) {
    return wire::ToGrpcStatus(
        absl::InvalidArgumentError(absl::StrCat("stamp_ns must be >= 0 (0: now), got ", stamp_ns)));
  }
  v1::RobotState state;
  FillRobotState(&state);
  if (stamp_ns != 0) {
    if (stamp_ns > state.joints().header().stamp_ns()) {
      return wire::ToGrpcStatus(absl::OutOfRangeError(
          absl::StrCat("stamp_ns ", stamp_ns, " is after the rig's clock (",
                       state.joints().header().stamp_ns(), "): no joint state is known then")));
    }
    absl::StatusOr<hardware::JointSnapshot> then = rig_->joints().At(stamp_ns);
    if (!then.ok()) {
      return wire::ToGrpcStatus(absl::OutOfRangeError(
          absl::StrCat("stamp_ns ", stamp_ns, ": ", then.status().message())));
    }
    state.clear_joints();
    ToJointState(*then, state.mutable_joints());
  }
  *response = std::move(state);
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::StreamRobotState(grpc::ServerContext* context,
                                                      const v1::StreamRobotStateRequest* request,
                                                      grpc::ServerWriter<v1::RobotState>* writer) {
  const double rate = request->rate_hz() == 0 ? 30.0 : request->rate_hz();
  if (!std::isfinite(rate) || rate <= 0 || rate > 1000) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("rate_hz must be in (0, 1000] (0: 30 Hz), got ", request->rate_hz())));
  }
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate));
  auto next = std::chrono::steady_clock::now();
  while (!context->IsCancelled()) {
    v1::RobotState state;
    FillRobotState(&state);
    if (!writer->Write(state)) break;
    next += period;
    std::this_thread::sleep_until(next);
  }
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::Stop(grpc::ServerContext*,
                                          const v1::GatewayStopRequest* request,
                                          v1::GatewayStopResponse*) {
  rig_->gate().Stop(request->reason());
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::Resume(grpc::ServerContext*, const v1::ResumeRequest*,
                                            v1::ResumeResponse*) {
  rig_->gate().Resume();
  return grpc::Status::OK;
}

absl::StatusOr<chassis::NamedService> BuildHardwareGatewayService(
    const chassis::ChassisConfig& config) {
  YAML::Node section;
  if (config.document.IsMap() && config.document["hardware_gateway"])
    section = config.document["hardware_gateway"];
  const std::string base_dir =
      config.source_path.empty() ? ""
                                 : std::filesystem::path(config.source_path).parent_path().string();
  absl::StatusOr<std::unique_ptr<hardware::Rig>> rig = hardware::BuildRig(section, base_dir);
  if (!rig.ok()) return rig.status();
  return chassis::NamedService{v1::HardwareGateway::service_full_name(),
                               std::make_unique<HardwareGatewayService>(*std::move(rig))};
}

}  // namespace designate::gateway_service
