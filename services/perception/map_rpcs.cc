// The perception service's map RPCs: InsertCloud, CastRay, Refine, ClearMap and GetMapInfo.
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/perception/cloud_batch.h"
#include "libs/perception/ray_cast.h"
#include "proto/wire/convert.h"
#include "proto/wire/limits.h"
#include "proto/wire/status.h"
#include "services/perception/cloud_decoder.h"
#include "services/perception/perception_service.h"

namespace designate::perception_service {
namespace {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

perception::CastMode ModeOf(v1::CastRayRequest::Mode mode) {
  return mode == v1::CastRayRequest::PAPER ? perception::CastMode::kPaper
                                           : perception::CastMode::kRefined;
}

// Casts at another resolution than the map's index the points again at it (docs/limits.md):
// bounded below so the walk along a ray stays short, above so the cells mean something.
constexpr double kMinCastResolutionM = 0.001, kMaxCastResolutionM = 1.0;
// No voxel holds more points than this by default (VoxelMapOptions.max_points_per_voxel is 256).
constexpr uint32_t kMaxMinPoints = 1'000'000;

absl::Status CheckCastOptions(v1::CastRayRequest::Mode mode, uint32_t min_points,
                              double resolution) {
  if (!v1::CastRayRequest::Mode_IsValid(mode)) {
    return absl::InvalidArgumentError(absl::StrCat("mode ", mode, " is not a CastRayRequest.Mode"));
  }
  if (absl::Status s = wire::CheckAtMost(min_points, "min_points", kMaxMinPoints); !s.ok()) {
    return s;
  }
  if (resolution != 0 &&
      !(resolution >= kMinCastResolutionM && resolution <= kMaxCastResolutionM)) {
    return absl::InvalidArgumentError(
        absl::StrCat("resolution_m ", resolution, " is not 0 (the map's) or within [",
                     kMinCastResolutionM, ", ", kMaxCastResolutionM, "] m"));
  }
  return absl::OkStatus();
}

}  // namespace

// The adapter decodes each chunk (layout, bytes, the sensor pose and joints at its time); the
// library's CloudBatch moves the points into the map frame, self-filters and inserts them.
absl::Status PerceptionService::InsertChunks(const NextChunk& next,
                                             v1::InsertCloudResponse* response) {
  v1::PointCloudChunk chunk;
  if (!next(&chunk)) return absl::InvalidArgumentError("the stream held no chunk");
  if (chunk.layout().fields_size() == 0) {
    return absl::InvalidArgumentError(
        "the first chunk must carry the cloud's layout: it has no fields (x, y and z are needed)");
  }
  const v1::PointCloud layout = chunk.layout();
  absl::StatusOr<XyzDecoder> decoder = XyzDecoder::Create(layout);
  if (!decoder.ok()) return decoder.status();
  perception::CloudBatch batch({.max_points = settings_.max_cloud_points}, self_filter_.get());
  int64_t stamp_ns = layout.header().stamp_ns();
  int index = 0;
  do {
    const std::string where = absl::StrCat("chunk ", index++);
    absl::StatusOr<Eigen::VectorXd> q = PositionsFrom(chunk.joint_state());
    if (!q.ok())
      return absl::Status(q.status().code(), absl::StrCat(where, ": ", q.status().message()));
    v1::TransformStamped identity;
    if (!chunk.has_sensor_pose()) {
      identity.mutable_header()->set_frame_id(layout.header().frame_id());
      identity.mutable_transform()->mutable_rotation()->set_w(1.0);
    } else if (stamp_ns == 0) {
      stamp_ns = chunk.sensor_pose().header().stamp_ns();
    }
    absl::StatusOr<Eigen::Isometry3d> X_MS = chunk.has_sensor_pose()
                                                 ? PoseInMap(chunk.sensor_pose(), *q, "sensor_pose")
                                                 : PoseInMap(identity, *q, "layout.header");
    if (!X_MS.ok()) return X_MS.status();
    std::vector<Eigen::Vector3f> p_S;
    uint64_t invalid = 0;
    if (absl::Status s = decoder->Append(chunk.data(), &p_S, &invalid); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": ", s.message()));
    }
    const uint64_t received = decoder->PointsIn(chunk.data().size());
    if (absl::Status s = batch.AddLine(*X_MS, *q, std::move(p_S), received, invalid); !s.ok())
      return s;
  } while (next(&chunk));
  if (layout.width() > 0 && layout.height() > 0 &&
      batch.received() != static_cast<uint64_t>(layout.width()) * layout.height()) {
    return absl::InvalidArgumentError(absl::StrCat("the chunks hold ", batch.received(),
                                                   " points but the layout says width ",
                                                   layout.width(), " x height ", layout.height()));
  }
  MutexLock lock(&map_mutex_);
  absl::StatusOr<perception::CloudBatchSummary> summary =
      batch.Commit(*map_, stamp_ns != 0 ? stamp_ns : NowNs());
  if (!summary.ok()) return summary.status();
  response->set_points_received(summary->received);
  response->set_points_inserted(summary->inserted);
  response->set_points_self_filtered(summary->self_filtered);
  response->set_points_invalid(summary->invalid);
  response->set_points_outside_map(summary->outside);
  FillMapInfo(response->mutable_map());
  return absl::OkStatus();
}

grpc::Status PerceptionService::InsertCloud(grpc::ServerContext*,
                                            grpc::ServerReader<v1::PointCloudChunk>* reader,
                                            v1::InsertCloudResponse* response) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  return wire::ToGrpcStatus(
      InsertChunks([reader](v1::PointCloudChunk* chunk) { return reader->Read(chunk); }, response));
}

absl::Status PerceptionService::InsertFrame(const std::vector<v1::PointCloudChunk>& frame) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return s;
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return s;
  size_t at = 0;
  v1::InsertCloudResponse ignored;
  return InsertChunks(
      [&](v1::PointCloudChunk* chunk) {
        if (at == frame.size()) return false;
        *chunk = frame[at++];
        return true;
      },
      &ignored);
}

absl::StatusOr<perception::CastResult> PerceptionService::Cast(const Eigen::Vector3d& o_M,
                                                               const Eigen::Vector3d& d_M,
                                                               v1::CastRayRequest::Mode mode,
                                                               uint32_t min_points,
                                                               double resolution) {
  if (absl::Status s = CheckCastOptions(mode, min_points, resolution); !s.ok()) return s;
  MutexLock lock(&map_mutex_);
  if (resolution != 0) {  // index once at that resolution, not once per cast.
    if (absl::Status s = map_->IndexAt(resolution); !s.ok()) return s;
  }
  return perception::CastRay(
      *map_, o_M, d_M,
      {.mode = ModeOf(mode),
       .min_points = min_points == 0 ? kDefaultMinPointsPerVoxel : static_cast<int>(min_points),
       .resolution_m = resolution});
}

// A miss (the library's NOT_FOUND: nothing along the ray holds enough points) is an answer the
// caller branches on; every other failure stays an error.
grpc::Status PerceptionService::AnswerCast(const absl::StatusOr<perception::CastResult>& result,
                                           v1::CastRayResponse* response) const {
  if (result.ok()) {
    FillCast(*result, response);
    response->set_found(true);
    return grpc::Status::OK;
  }
  if (result.status().code() == absl::StatusCode::kNotFound) {
    response->set_found(false);
    response->set_message(std::string(result.status().message()));
    return grpc::Status::OK;
  }
  return wire::ToGrpcStatus(result.status());
}

void PerceptionService::FillCast(const perception::CastResult& result,
                                 v1::CastRayResponse* response) const {
  wire::ToProto(result.p_MPoi_M, response->mutable_poi());
  response->set_frame_id(map_frame_);
  response->set_distance_m(result.distance_m);
  response->set_confidence(result.confidence);
  response->set_voxels_crossed(result.voxels_crossed);
  response->set_voxels_rejected(result.voxels_rejected);
  response->set_points_in_voxel(result.points_in_voxel);
  v1::PoiQuality* quality = response->mutable_quality();
  quality->set_refined(result.refined);
  quality->set_fit_rms_m(result.fit_rms_m);
  quality->set_incidence_rad(result.incidence_rad);
  quality->set_points_fitted(result.points_fitted);
  quality->set_confidence(result.confidence);
  quality->set_passed_m(result.passed_m);
}

grpc::Status PerceptionService::CastRay(grpc::ServerContext*, const v1::CastRayRequest* request,
                                        v1::CastRayResponse* response) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  const std::string& frame = request->ray().header().frame_id();
  if (!frame.empty() && frame != map_frame_) {
    return wire::ToGrpcStatus(absl::NotFoundError(
        absl::StrCat("ray.header.frame_id '", frame, "': the map is in '", map_frame_, "'")));
  }
  absl::StatusOr<Eigen::Vector3d> o = wire::FromProto(request->ray().origin(), "ray.origin");
  absl::StatusOr<Eigen::Vector3d> d = wire::FromProto(request->ray().direction(), "ray.direction");
  if (!o.ok()) return wire::ToGrpcStatus(o.status());
  if (!d.ok()) return wire::ToGrpcStatus(d.status());
  absl::StatusOr<perception::CastResult> result =
      Cast(*o, *d, request->mode(), request->min_points(), request->resolution_m());
  return AnswerCast(result, response);
}

grpc::Status PerceptionService::Refine(grpc::ServerContext*, const v1::RefineRequest* request,
                                       v1::CastRayResponse* response) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  absl::StatusOr<Eigen::Vector3d> ray_C =
      RayThroughPixel(request->has_camera_info() ? &request->camera_info() : nullptr,
                      request->camera_id(), request->pixel());
  if (!ray_C.ok()) return wire::ToGrpcStatus(ray_C.status());
  if (!request->has_x_map_camera()) {
    return wire::ToGrpcStatus(
        absl::InvalidArgumentError("X_map_camera (the camera pose at capture time) is required"));
  }
  const std::string& frame = request->x_map_camera().header().frame_id();
  if (!frame.empty() && frame != map_frame_) {
    return wire::ToGrpcStatus(absl::NotFoundError(absl::StrCat(
        "X_map_camera.header.frame_id '", frame, "': the map is in '", map_frame_, "'")));
  }
  absl::StatusOr<Eigen::Isometry3d> X_MC =
      wire::FromProto(request->x_map_camera().transform(), "X_map_camera");
  if (!X_MC.ok()) return wire::ToGrpcStatus(X_MC.status());
  absl::StatusOr<perception::CastResult> result = Cast(X_MC->translation(), X_MC->linear() * *ray_C,
                                                       request->mode(), request->min_points(), 0.0);
  return AnswerCast(result, response);
}

grpc::Status PerceptionService::ClearMap(grpc::ServerContext*, const v1::ClearMapRequest*,
                                         v1::ClearMapResponse*) {
  MutexLock lock(&map_mutex_);
  map_->Clear();
  return grpc::Status::OK;
}

grpc::Status PerceptionService::GetMapInfo(grpc::ServerContext*, const v1::GetMapInfoRequest*,
                                           v1::MapInfo* info) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  MutexLock lock(&map_mutex_);
  FillMapInfo(info);
  return grpc::Status::OK;
}

grpc::Status PerceptionService::GetOccupiedVoxels(grpc::ServerContext*,
                                                  const v1::GetOccupiedVoxelsRequest* request,
                                                  v1::VoxelSet* voxels) {
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  if (absl::Status s = wire::CheckAtMost(request->min_points(), "min_points", kMaxMinPoints);
      !s.ok()) {
    return wire::ToGrpcStatus(s);
  }
  absl::StatusOr<Eigen::Vector3d> p_MoC_M =
      wire::FromProto(request->within().center(), "within.center");
  if (!p_MoC_M.ok()) return wire::ToGrpcStatus(p_MoC_M.status());
  const double radius_m = request->within().radius();
  if (!std::isfinite(radius_m) || radius_m < 0) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("within.radius must be finite and >= 0 (0: the whole map), got ", radius_m)));
  }
  MutexLock lock(&map_mutex_);
  const double resolution_m = map_->options().resolution_m;
  voxels->set_frame_id(map_frame_);
  voxels->set_resolution_m(resolution_m);
  // A voxel's cube reaches within the sphere when its centre is within the radius plus the
  // cube's half diagonal.
  const double reach_m = radius_m + resolution_m * std::sqrt(3.0) / 2;
  for (const Eigen::Vector3d& c :
       map_->OccupiedVoxels(request->min_points() == 0 ? kDefaultMinPointsPerVoxel
                                                       : static_cast<int>(request->min_points()))) {
    if (radius_m > 0 && (c - *p_MoC_M).squaredNorm() > reach_m * reach_m) continue;
    wire::ToProto(c, voxels->add_centers());
  }
  return grpc::Status::OK;
}

void PerceptionService::FillMapInfo(v1::MapInfo* info) const {
  const perception::MapStats stats = map_->Stats();
  info->set_frame_id(map_frame_);
  info->set_resolution_m(stats.resolution_m);
  info->set_points(stats.points);
  info->set_occupied_voxels(stats.occupied_voxels);
  info->set_scans(stats.scans);
  info->set_newest_scan_stamp_ns(stats.newest_scan_stamp_ns);
  wire::ToProto(stats.min_bound, info->mutable_min_bound());
  wire::ToProto(stats.max_bound, info->mutable_max_bound());
}

}  // namespace designate::perception_service
