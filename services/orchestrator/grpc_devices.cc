// orchestration::Devices over the hardware gateway's stub.

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "services/chassis/relay_cancel.h"
#include "services/orchestrator/grpc_ports.h"

namespace designate::orchestrator_service {
namespace {

using orchestration::CancelFn;
using wire::FromProto;
using wire::ToProto;

absl::Status Answer(const grpc::Status& status) { return wire::FromGrpcStatus(status, "gateway"); }

class GrpcDevices final : public orchestration::Devices {
 public:
  GrpcDevices(v1::HardwareGateway::Stub* gateway, CallTimeouts timeouts)
      : gateway_(gateway), timeouts_(timeouts) {}

  absl::StatusOr<orchestration::CameraView> GetCamera(const std::string& camera_id) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetCameraInfoRequest request;
    request.set_camera_id(camera_id);
    v1::CameraInfo info;
    if (grpc::Status s = gateway_->GetCameraInfo(&c, request, &info); !s.ok()) return Answer(s);
    return orchestration::CameraView{.camera_id = camera_id,
                                     .frame_id = info.header().frame_id(),
                                     .calibration = wire::CalibrationFromProto(info)};
  }

  absl::StatusOr<orchestration::JointState> GetJointState(int64_t stamp_ns) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetRobotStateRequest request;
    request.set_stamp_ns(stamp_ns);
    v1::RobotState state;
    if (grpc::Status s = gateway_->GetRobotState(&c, request, &state); !s.ok()) return Answer(s);
    return FromProto(state.joints());
  }

  absl::StatusOr<int64_t> Aim(double pan, double tilt) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.scan_s);
    v1::AimRequest request;
    request.mutable_angles()->set_pan(pan);
    request.mutable_angles()->set_tilt(tilt);
    v1::AimResponse aimed;
    if (grpc::Status s = gateway_->Aim(&c, request, &aimed); !s.ok()) return Answer(s);
    return aimed.device_time_ns();
  }

  absl::StatusOr<int64_t> Scan(const std::string& sensor_id, const orchestration::ScanPlan& window,
                               orchestration::MapWriter& map, const CancelFn& cancelled) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.scan_s);
    v1::ScanRequest request;
    request.set_sensor_id(sensor_id);
    request.set_pan(window.pan);
    request.set_tilt_center(window.tilt_center);
    request.set_tilt_range(window.tilt_range);
    request.set_not_before_ns(window.not_before_ns);
    if (window.look_at_B) {
      request.set_use_look_at(true);
      wire::ToProto(*window.look_at_B, request.mutable_look_at()->mutable_point());
      request.set_extent_m(window.extent_m);
    }
    auto reader = gateway_->Scan(&c, request);
    const chassis::RelayCancel watch(cancelled, &c, kCancelPoll);  // a stalled stream too.
    v1::ScanChunk chunk;
    int64_t device_ns = 0;
    bool writing = true;
    while (reader->Read(&chunk)) {
      if (!writing) c.TryCancel();
      if (chunk.last()) {
        device_ns = chunk.device_time_ns();
      } else if (writing) {
        writing = map.Write(std::move(*chunk.mutable_cloud()));
      }
    }
    if (grpc::Status s = reader->Finish(); !s.ok() && writing) return Answer(s);
    return device_ns;  // a broken insertion: MapWriter::Finish says why.
  }

  absl::StatusOr<bool> Execute(const orchestration::Trajectory& trajectory,
                               const std::function<void(double)>& progress,
                               const CancelFn& cancelled) override {
    grpc::ClientContext c;
    SetDeadline(&c, trajectory.duration_s() + timeouts_.call_s);
    v1::ExecuteTrajectoryRequest request;
    ToProto(trajectory, request.mutable_trajectory());
    auto reader = gateway_->ExecuteTrajectory(&c, request);
    const chassis::RelayCancel watch(cancelled, &c,
                                     kCancelPoll);  // a Stop, or the OCU went away: the arm stops.
    v1::TrajectoryProgress update;
    bool done = false;
    while (reader->Read(&update)) {
      done = update.done();
      progress(update.fraction());
    }
    if (grpc::Status s = reader->Finish(); !s.ok()) return Answer(s);
    return done;
  }

  absl::StatusOr<int64_t> DriveBase(const geometry::Pose2d& goal,
                                    const std::function<bool(double)>& progress,
                                    const CancelFn& cancelled) override {
    grpc::ClientContext c;
    v1::DriveBaseRequest request;
    request.mutable_goal()->set_x(goal.x);
    request.mutable_goal()->set_y(goal.y);
    request.mutable_goal()->set_yaw(goal.yaw);
    SetDeadline(&c, timeouts_.scan_s);
    auto reader = gateway_->DriveBase(&c, request);
    const chassis::RelayCancel watch(cancelled, &c, kCancelPoll);
    v1::BaseProgress update;
    int64_t start_ns = 0, last_ns = 0;
    bool stopping = false;
    while (reader->Read(&update)) {
      if (start_ns == 0) start_ns = update.state().stamp_ns();
      last_ns = update.state().stamp_ns();
      // The map shows the way blocked: the base stops (the RelayCancel stops it when cancelled).
      if (!stopping && !progress(update.fraction())) {
        stopping = true;
        c.TryCancel();
      }
    }
    if (grpc::Status s = reader->Finish(); !s.ok()) return Answer(s);
    return last_ns - start_ns;
  }

 private:
  v1::HardwareGateway::Stub* gateway_;
  CallTimeouts timeouts_;
};

}  // namespace

std::unique_ptr<orchestration::Devices> MakeGrpcDevices(v1::HardwareGateway::Stub* gateway,
                                                        CallTimeouts timeouts) {
  return std::make_unique<GrpcDevices>(gateway, timeouts);
}

}  // namespace designate::orchestrator_service
