// orchestration::Perception over the perception service's stub.

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "services/orchestrator/grpc_ports.h"

namespace designate::orchestrator_service {
namespace {

using wire::FromProto;
using wire::ToProto;

absl::Status Answer(const grpc::Status& status) {
  return wire::FromGrpcStatus(status, "perception");
}

// What perception answered cannot be used: INTERNAL, naming it.
absl::Status BadAnswer(const absl::Status& status) {
  return absl::InternalError(absl::StrCat("perception answered: ", status.message()));
}

class GrpcMapWriter final : public orchestration::MapWriter {
 public:
  GrpcMapWriter(v1::Perception::Stub* perception, double timeout_s) {
    SetDeadline(&context_, timeout_s);
    writer_ = perception->InsertCloud(&context_, &response_);
  }
  bool Write(orchestration::ScanChunk chunk) override {
    const auto* cloud = std::any_cast<v1::PointCloudChunk>(&chunk);
    return cloud != nullptr && writer_->Write(*cloud);
  }
  absl::StatusOr<orchestration::InsertSummary> Finish() override {
    writer_->WritesDone();
    if (grpc::Status s = writer_->Finish(); !s.ok()) return Answer(s);
    return orchestration::InsertSummary{.points_received = response_.points_received(),
                                        .points_inserted = response_.points_inserted(),
                                        .points_self_filtered = response_.points_self_filtered(),
                                        .points_invalid = response_.points_invalid(),
                                        .points_outside = response_.points_outside_map()};
  }

 private:
  grpc::ClientContext context_;
  v1::InsertCloudResponse response_;
  std::unique_ptr<grpc::ClientWriter<v1::PointCloudChunk>> writer_;
};

class GrpcPerception final : public orchestration::Perception {
 public:
  GrpcPerception(v1::Perception::Stub* perception, CallTimeouts timeouts)
      : perception_(perception), timeouts_(timeouts) {}

  absl::StatusOr<orchestration::Ray> PixelToRay(const orchestration::CameraView& camera,
                                                const Eigen::Vector2d& pixel,
                                                const Eigen::Isometry3d& X_BC,
                                                const std::string& base_frame) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::PixelToRayRequest request;
    wire::ToProto(camera.calibration, request.mutable_camera_info());
    request.mutable_camera_info()->mutable_header()->set_frame_id(camera.frame_id);
    request.mutable_pixel()->set_u(pixel.x());
    request.mutable_pixel()->set_v(pixel.y());
    request.mutable_x_target_camera()->mutable_header()->set_frame_id(base_frame);
    wire::ToProto(X_BC, request.mutable_x_target_camera()->mutable_transform());
    v1::PixelToRayResponse response;
    if (grpc::Status s = perception_->PixelToRay(&c, request, &response); !s.ok()) return Answer(s);
    absl::StatusOr<orchestration::Ray> ray = FromProto(response.ray(), "ray");
    if (!ray.ok()) return BadAnswer(ray.status());
    ray->frame_id = base_frame;
    return ray;
  }

  absl::StatusOr<orchestration::PoiEstimate> EstimatePoi(
      const orchestration::Ray& ray, const orchestration::RobotBounds& bounds) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::EstimatePoiRequest request;
    ToProto(ray, request.mutable_ray());
    wire::ToProto(bounds.workspace_center_B, request.mutable_workspace()->mutable_center());
    request.mutable_workspace()->set_radius(bounds.workspace_radius_m);
    wire::ToProto(bounds.ground_point_B, request.mutable_ground_point());
    wire::ToProto(bounds.ground_normal_B, request.mutable_ground_normal());
    v1::EstimatePoiResponse r;
    if (grpc::Status s = perception_->EstimatePoi(&c, request, &r); !s.ok()) return Answer(s);
    absl::StatusOr<orchestration::PoiEstimate> estimate = FromProto(r, ray.frame_id);
    if (!estimate.ok()) return BadAnswer(estimate.status());
    return estimate;
  }

  absl::StatusOr<orchestration::ScanPlan> PlanScan(
      const orchestration::Ray& ray, const orchestration::PoiEstimate& estimate,
      const orchestration::JointState& now, const orchestration::RangeSensorInfo& sensor,
      const std::vector<std::string>& ptu_joint_names) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::PlanScanRequest request;
    ToProto(ray, request.mutable_ray());
    ToProto(estimate, request.mutable_estimate());
    ToProto(now, request.mutable_joint_state());
    if (!sensor.id.empty()) ToProto(sensor, request.mutable_sensor());
    for (const std::string& name : ptu_joint_names) request.add_ptu_joint_names(name);
    v1::PlanScanResponse window;
    if (grpc::Status s = perception_->PlanScan(&c, request, &window); !s.ok()) return Answer(s);
    return FromProto(window);
  }

  absl::StatusOr<orchestration::CastOutcome> CastRay(const orchestration::Ray& ray,
                                                     orchestration::CastMode mode) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::CastRayRequest request;
    ToProto(ray, request.mutable_ray());
    request.set_mode(ToProto(mode));
    v1::CastRayResponse hit;
    if (grpc::Status s = perception_->CastRay(&c, request, &hit); !s.ok()) {
      // An empty map (a perception restart, a ClearMap) holds nothing along any ray: a miss too.
      if (s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
        return orchestration::CastOutcome{.miss_reason = s.error_message()};
      }
      return Answer(s);
    }
    return FromProto(hit);
  }

  absl::StatusOr<std::unique_ptr<orchestration::MapWriter>> BeginInsert() override {
    return std::make_unique<GrpcMapWriter>(perception_, timeouts_.scan_s);
  }

  absl::StatusOr<orchestration::VoxelSet> GetOccupiedVoxels(
      const orchestration::MapRegion& within) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetOccupiedVoxelsRequest request;
    wire::ToProto(within.p_MoC_M, request.mutable_within()->mutable_center());
    request.mutable_within()->set_radius(within.radius_m);
    v1::VoxelSet voxels;
    if (grpc::Status s = perception_->GetOccupiedVoxels(&c, request, &voxels); !s.ok())
      return Answer(s);
    return FromProto(voxels);
  }

  absl::StatusOr<int64_t> NewestScanStamp() override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::MapInfo info;
    if (grpc::Status s = perception_->GetMapInfo(&c, {}, &info); !s.ok()) return Answer(s);
    return info.newest_scan_stamp_ns();
  }

 private:
  v1::Perception::Stub* perception_;
  CallTimeouts timeouts_;
};

}  // namespace

absl::StatusOr<std::string> MapFrameOf(v1::Perception::Stub* perception, CallTimeouts timeouts) {
  grpc::ClientContext c;
  SetDeadline(&c, timeouts.call_s);
  v1::MapInfo info;
  if (grpc::Status s = perception->GetMapInfo(&c, {}, &info); !s.ok()) return Answer(s);
  return info.frame_id();
}

std::unique_ptr<orchestration::Perception> MakeGrpcPerception(v1::Perception::Stub* perception,
                                                              CallTimeouts timeouts) {
  return std::make_unique<GrpcPerception>(perception, timeouts);
}

}  // namespace designate::orchestrator_service
