#pragma once

// gRPC adapter for the devices (designate.v1.HardwareGateway) over a hardware::Rig. Requests are
// checked and converted here; the rig's devices do the work. Motion RPCs are in motion_rpcs.cc.

#include <memory>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "hardware_gateway/rig.h"
#include "services/chassis/config.h"
#include "services/chassis/server.h"

namespace designate::gateway_service {

class HardwareGatewayService final : public v1::HardwareGateway::Service {
 public:
  explicit HardwareGatewayService(std::unique_ptr<hardware::Rig> rig);
  ~HardwareGatewayService() override;

  grpc::Status GetRobotDescription(grpc::ServerContext*, const v1::GetRobotDescriptionRequest*,
                                   v1::RobotDescription*) override;
  grpc::Status ListCameras(grpc::ServerContext*, const v1::ListCamerasRequest*,
                           v1::ListCamerasResponse*) override;
  grpc::Status GetCameraInfo(grpc::ServerContext*, const v1::GetCameraInfoRequest*,
                             v1::CameraInfo*) override;
  grpc::Status GetFrame(grpc::ServerContext*, const v1::GetFrameRequest*, v1::Frame*) override;
  grpc::Status StreamFrames(grpc::ServerContext*, const v1::StreamFramesRequest*,
                            grpc::ServerWriter<v1::Frame>*) override;
  grpc::Status GetRobotState(grpc::ServerContext*, const v1::GetRobotStateRequest*,
                             v1::RobotState*) override;
  grpc::Status StreamRobotState(grpc::ServerContext*, const v1::StreamRobotStateRequest*,
                                grpc::ServerWriter<v1::RobotState>*) override;
  grpc::Status Aim(grpc::ServerContext*, const v1::AimRequest*, v1::AimResponse*) override;
  grpc::Status Scan(grpc::ServerContext*, const v1::ScanRequest*,
                    grpc::ServerWriter<v1::ScanChunk>*) override;
  grpc::Status StreamScan(grpc::ServerContext*, const v1::StreamScanRequest*,
                          grpc::ServerWriter<v1::ScanChunk>*) override;
  grpc::Status ExecuteTrajectory(grpc::ServerContext*, const v1::ExecuteTrajectoryRequest*,
                                 grpc::ServerWriter<v1::TrajectoryProgress>*) override;
  grpc::Status GetBaseState(grpc::ServerContext*, const v1::GetBaseStateRequest*,
                            v1::BaseState*) override;
  grpc::Status DriveBase(grpc::ServerContext*, const v1::DriveBaseRequest*,
                         grpc::ServerWriter<v1::BaseProgress>*) override;
  grpc::Status DriveBaseVelocity(grpc::ServerContext*, const v1::DriveBaseVelocityRequest*,
                                 v1::BaseState*) override;
  grpc::Status Stop(grpc::ServerContext*, const v1::GatewayStopRequest*,
                    v1::GatewayStopResponse*) override;
  grpc::Status Resume(grpc::ServerContext*, const v1::ResumeRequest*, v1::ResumeResponse*) override;
  grpc::Status GetDiagnostics(grpc::ServerContext*, const v1::GetDiagnosticsRequest*,
                              v1::GetDiagnosticsResponse*) override;

  hardware::Rig& rig() { return *rig_; }

 private:
  void FillRobotState(v1::RobotState* state) const;
  void FillBaseInfo(v1::RobotDescription* description) const;
  absl::StatusOr<Eigen::Vector3d> PointInWorld(const v1::PointStamped& point,
                                               const char* field) const;
  absl::StatusOr<hardware::SweepWindow> WindowFor(const v1::ScanRequest& request,
                                                  const hardware::RangeSensor& sensor) const;
  /// One Sweep of `sensor`, each line written as a ScanChunk; the sweep's device time.
  absl::StatusOr<double> SweepInto(hardware::RangeSensor& sensor,
                                   const hardware::SweepWindow& window,
                                   grpc::ServerContext* context,
                                   grpc::ServerWriter<v1::ScanChunk>* writer) const;

  std::unique_ptr<hardware::Rig> rig_;
};

/// The service over the rig the config's hardware_gateway section describes (none: the built-in
/// simulated EOD rig). Errors name the key or file.
absl::StatusOr<chassis::NamedService> BuildHardwareGatewayService(
    const chassis::ChassisConfig& config);

}  // namespace designate::gateway_service
