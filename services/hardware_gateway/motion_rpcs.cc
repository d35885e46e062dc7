// The gateway's motion RPCs: Aim, Scan, StreamScan and ExecuteTrajectory.
#include <algorithm>
#include <chrono>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "hardware_gateway/aiming.h"
#include "proto/wire/convert.h"
#include "proto/wire/status.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/hardware_gateway/proto_convert.h"

namespace designate::gateway_service {
namespace {

constexpr double kDefaultExtentM = 1.0;       // Scan look_at with extent_m = 0.
constexpr double kDefaultStreamRateHz = 2.0;  // StreamScan with rate_hz = 0.

grpc::Status NoDevice(const char* what) {
  return wire::ToGrpcStatus(absl::NotFoundError(absl::StrCat("this rig has no ", what)));
}

absl::Status CheckAngle(const char* name, double value) {
  if (std::isfinite(value)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(name, " is not finite (", value, ")"));
}

}  // namespace

absl::StatusOr<Eigen::Vector3d> HardwareGatewayService::PointInWorld(const v1::PointStamped& point,
                                                                     const char* field) const {
  absl::StatusOr<Eigen::Vector3d> p_F =
      wire::FromProto(point.point(), absl::StrCat(field, ".point"));
  if (!p_F.ok()) return p_F.status();
  const std::string frame = point.header().frame_id().empty() ? rig_->description().arm_base_link
                                                              : point.header().frame_id();
  absl::StatusOr<int> link = rig_->model().FindLink(frame);
  if (!link.ok()) {
    return absl::NotFoundError(
        absl::StrCat(field, ".header.frame_id '", frame, "' is not a link of the robot"));
  }
  return Eigen::Vector3d(rig_->model().CalcLinkPose(*link, rig_->joints().Get().positions) * *p_F);
}

grpc::Status HardwareGatewayService::Aim(grpc::ServerContext*, const v1::AimRequest* request,
                                         v1::AimResponse* response) {
  hardware::PanTilt* ptu = rig_->pan_tilt();
  if (ptu == nullptr) return NoDevice("pan-tilt unit");
  double pan = 0.0, tilt = 0.0;
  if (request->has_angles()) {
    pan = request->angles().pan();
    tilt = request->angles().tilt();
    if (absl::Status s = CheckAngle("angles.pan", pan); !s.ok()) return wire::ToGrpcStatus(s);
    if (absl::Status s = CheckAngle("angles.tilt", tilt); !s.ok()) return wire::ToGrpcStatus(s);
  } else if (request->has_look_at()) {
    absl::StatusOr<Eigen::Vector3d> p_W = PointInWorld(request->look_at(), "look_at");
    if (!p_W.ok()) return wire::ToGrpcStatus(p_W.status());
    absl::StatusOr<robot_model::LookAtAngles> angles = hardware::LookAtPoint(*rig_, *p_W);
    if (!angles.ok()) return wire::ToGrpcStatus(angles.status());
    pan = angles->pan;
    tilt = angles->tilt;
  } else if (rig_->PointedSensor() != nullptr) {  // empty request: the default scan pose.
    const hardware::SweepWindow window = rig_->PointedSensor()->DefaultWindow();
    pan = window.pan;
    tilt = (window.tilt_min + window.tilt_max) / 2;
  }
  absl::StatusOr<double> device_time = ptu->MoveTo(pan, tilt);
  if (!device_time.ok()) return wire::ToGrpcStatus(device_time.status());
  const hardware::PanTiltState reached = ptu->State();
  response->mutable_reached()->set_pan(reached.pan);
  response->mutable_reached()->set_tilt(reached.tilt);
  response->set_device_time_ns(static_cast<int64_t>(*device_time * 1e9));
  return grpc::Status::OK;
}

absl::StatusOr<hardware::SweepWindow> HardwareGatewayService::WindowFor(
    const v1::ScanRequest& request, const hardware::RangeSensor& sensor) const {
  hardware::PanTilt* ptu = rig_->pan_tilt();
  if (request.use_look_at()) {
    if (ptu == nullptr)
      return absl::FailedPreconditionError("use_look_at needs a pan-tilt unit; this rig has none");
    const double extent = request.extent_m() == 0 ? kDefaultExtentM : request.extent_m();
    absl::StatusOr<Eigen::Vector3d> p_W = PointInWorld(request.look_at(), "look_at");
    if (!p_W.ok()) return p_W.status();
    return hardware::LookAtWindow(*rig_, *p_W, extent);
  }
  if (request.tilt_range() == 0) return sensor.DefaultWindow();
  for (const auto& [name, value] :
       {std::pair{"tilt_center", request.tilt_center()},
        std::pair{"tilt_range", request.tilt_range()}, std::pair{"pan", request.pan()}}) {
    if (absl::Status s = CheckAngle(name, value); !s.ok()) return s;
  }
  if (request.tilt_range() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("tilt_range must be > 0 (0: the default window), got ", request.tilt_range()));
  }
  const hardware::SweepWindow window{request.pan(),
                                     request.tilt_center() - request.tilt_range() / 2,
                                     request.tilt_center() + request.tilt_range() / 2};
  if (ptu != nullptr) {
    if (absl::Status s = hardware::CheckTiltsUsed(window, sensor.kind(), *ptu); !s.ok()) return s;
  }
  return window;
}

grpc::Status HardwareGatewayService::Scan(grpc::ServerContext* context,
                                          const v1::ScanRequest* request,
                                          grpc::ServerWriter<v1::ScanChunk>* writer) {
  absl::StatusOr<hardware::RangeSensor*> found = rig_->FindRangeSensor(request->sensor_id());
  if (!found.ok()) return wire::ToGrpcStatus(found.status());
  hardware::RangeSensor* sensor = *found;
  if (absl::Status s = rig_->gate().CheckMotionAllowed(); !s.ok()) return wire::ToGrpcStatus(s);
  absl::StatusOr<hardware::SweepWindow> window = WindowFor(*request, *sensor);
  if (!window.ok()) return wire::ToGrpcStatus(window.status());
  if (request->not_before_ns() < 0) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("not_before_ns must be >= 0 (0: now), got ", request->not_before_ns())));
  }
  // A frame no sensor can take yet: refused before anything moves, as the proto says.
  constexpr int64_t kMaxAheadNs = 5'000'000'000;
  if (const int64_t now_ns = rig_->clock().NowNs();
      request->not_before_ns() > now_ns && request->not_before_ns() - now_ns > kMaxAheadNs) {
    return wire::ToGrpcStatus(
        absl::InvalidArgumentError(absl::StrCat("not_before_ns ", request->not_before_ns(),
                                                " is more than 5 s after the rig "
                                                "clock (",
                                                now_ns, ")")));
  }
  window->not_before_ns = request->not_before_ns();
  absl::StatusOr<double> device_time = SweepInto(*sensor, *window, context, writer);
  if (!device_time.ok()) return wire::ToGrpcStatus(device_time.status());
  v1::ScanChunk last;
  last.set_last(true);
  last.set_device_time_ns(static_cast<int64_t>(*device_time * 1e9));
  writer->Write(last);
  return grpc::Status::OK;
}

absl::StatusOr<double> HardwareGatewayService::SweepInto(
    hardware::RangeSensor& sensor, const hardware::SweepWindow& window,
    grpc::ServerContext* context, grpc::ServerWriter<v1::ScanChunk>* writer) const {
  const std::string world_frame = rig_->model().link(rig_->model().root_link()).name;
  bool first = true;
  return sensor.Sweep(window, [&](hardware::ScanLine line) {
    if (context->IsCancelled()) return false;
    v1::ScanChunk chunk;
    v1::PointCloudChunk* cloud = chunk.mutable_cloud();
    if (first) {
      FillXyzLayout(cloud->mutable_layout());
      cloud->mutable_layout()->mutable_header()->set_frame_id(sensor.frame_id());
      cloud->mutable_layout()->mutable_header()->set_stamp_ns(line.stamp_ns);
      cloud->mutable_layout()->set_height(1);
      first = false;
    }
    AppendXyz(line.p_SP_S, cloud->mutable_data());
    v1::TransformStamped* pose = cloud->mutable_sensor_pose();
    pose->mutable_header()->set_frame_id(world_frame);
    pose->mutable_header()->set_stamp_ns(line.stamp_ns);
    pose->set_child_frame_id(sensor.frame_id());
    wire::ToProto(line.X_WS, pose->mutable_transform());
    ToJointState(line.joints, chunk.mutable_joint_state());
    *cloud->mutable_joint_state() =
        chunk.joint_state();  // travels on with the cloud to perception.
    return writer->Write(chunk);
  });
}

grpc::Status HardwareGatewayService::StreamScan(grpc::ServerContext* context,
                                                const v1::StreamScanRequest* request,
                                                grpc::ServerWriter<v1::ScanChunk>* writer) {
  const double rate_hz = request->rate_hz() == 0 ? kDefaultStreamRateHz : request->rate_hz();
  if (!(rate_hz > 0) || rate_hz > 100) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
        "rate_hz must be in (0, 100] (0: ", kDefaultStreamRateHz, "), got ", request->rate_hz())));
  }
  absl::StatusOr<hardware::RangeSensor*> found = rig_->FindRangeSensor(request->sensor_id());
  if (!found.ok()) return wire::ToGrpcStatus(found.status());
  hardware::RangeSensor& sensor = **found;
  if (sensor.kind() != geometry::SensorKind::kContinuous3d) {
    return wire::ToGrpcStatus(absl::FailedPreconditionError(
        absl::StrCat("'", sensor.id(), "' is ", geometry::SensorKindName(sensor.kind()),
                     ", not continuous_3d: use Scan")));
  }
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  while (!context->IsCancelled()) {
    absl::StatusOr<double> device_time = SweepInto(sensor, {}, context, writer);
    if (device_time.ok()) {
      v1::ScanChunk last;  // the frame's end.
      last.set_last(true);
      last.set_device_time_ns(static_cast<int64_t>(*device_time * 1e9));
      if (!writer->Write(last)) break;
    } else if (!absl::IsAborted(device_time.status())) {  // ABORTED: a Scan has the sensor.
      if (context->IsCancelled()) break;
      return wire::ToGrpcStatus(device_time.status());
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    while (!context->IsCancelled() && std::chrono::steady_clock::now() < next)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return grpc::Status::OK;
}

grpc::Status HardwareGatewayService::ExecuteTrajectory(
    grpc::ServerContext* context, const v1::ExecuteTrajectoryRequest* request,
    grpc::ServerWriter<v1::TrajectoryProgress>* writer) {
  hardware::Manipulator* arm = rig_->arm();
  if (arm == nullptr) return NoDevice("arm");
  absl::StatusOr<hardware::ArmTrajectory> trajectory = FromProto(request->trajectory());
  if (!trajectory.ok()) return wire::ToGrpcStatus(trajectory.status());
  if (absl::Status s = arm->Validate(*trajectory); !s.ok()) return wire::ToGrpcStatus(s);
  if (absl::Status s = rig_->gate().CheckMotionAllowed(); !s.ok()) return wire::ToGrpcStatus(s);
  std::vector<int> arm_indices;
  for (const std::string& name : arm->joint_names())
    arm_indices.push_back(*rig_->joints().Index(name));
  const auto fill = [&](const hardware::JointSnapshot& all, v1::JointState* out) {
    out->mutable_header()->set_stamp_ns(all.stamp_ns);
    for (int index : arm_indices) {
      out->add_name(all.names[index]);
      out->add_position(all.positions[index]);
      out->add_velocity(all.velocities[index]);
    }
  };
  const absl::Status result = arm->Execute(*trajectory, [&](const hardware::ArmProgress& progress) {
    if (context->IsCancelled()) return false;
    v1::TrajectoryProgress message;
    message.set_fraction(progress.fraction);
    fill(progress.joints, message.mutable_joint_state());
    return writer->Write(message);
  });
  if (!result.ok()) return wire::ToGrpcStatus(result);
  v1::TrajectoryProgress done;
  done.set_fraction(1.0);
  done.set_done(true);
  fill(rig_->joints().Get(), done.mutable_joint_state());
  writer->Write(done);
  return grpc::Status::OK;
}

}  // namespace designate::gateway_service
