// The perception service's map RPCs: InsertCloud, CastRay, Refine, ClearMap and GetMapInfo.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "libs/perception/ray_cast.h"
#include "services/chassis/convert.h"
#include "services/chassis/status.h"
#include "services/perception/cloud_decoder.h"
#include "services/perception/perception_service.h"

namespace designate::perception_service {
namespace {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

perception::CastMode ModeOf(v1::CastRayRequest::Mode mode) {
  return mode == v1::CastRayRequest::PAPER ? perception::CastMode::kPaper : perception::CastMode::kRefined;
}

// What one InsertCloud stream adds up to before anything touches the map.
struct Pending {
  std::vector<Eigen::Vector3f> p_M;
  uint64_t received = 0, invalid = 0, self_filtered = 0;
  int64_t stamp_ns = 0;
};

}  // namespace

grpc::Status PerceptionService::InsertCloud(grpc::ServerContext*, grpc::ServerReader<v1::PointCloudChunk>* reader,
                                            v1::InsertCloudResponse* response) {
  v1::PointCloudChunk chunk;
  if (!reader->Read(&chunk)) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the stream held no chunk");
  if (chunk.layout().fields_size() == 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first chunk must carry the cloud's layout");
  }
  const v1::PointCloud layout = chunk.layout();
  absl::StatusOr<XyzDecoder> decoder = XyzDecoder::Create(layout);
  if (!decoder.ok()) return chassis::ToGrpcStatus(decoder.status());
  Pending pending;
  pending.stamp_ns = layout.header().stamp_ns();
  int index = 0;
  do {
    const std::string where = absl::StrCat("chunk ", index);
    absl::StatusOr<Eigen::VectorXd> q = PositionsFrom(chunk.joint_state());
    if (!q.ok()) return chassis::ToGrpcStatus(absl::Status(q.status().code(), absl::StrCat(where, ": ", q.status().message())));
    absl::StatusOr<Eigen::Isometry3d> X_MS = Eigen::Isometry3d::Identity();
    if (chunk.has_sensor_pose()) {
      X_MS = PoseInMap(chunk.sensor_pose(), *q, "sensor_pose");
      if (pending.stamp_ns == 0) pending.stamp_ns = chunk.sensor_pose().header().stamp_ns();
    } else {
      v1::TransformStamped identity;
      identity.mutable_header()->set_frame_id(layout.header().frame_id());
      identity.mutable_transform()->mutable_rotation()->set_w(1.0);
      X_MS = PoseInMap(identity, *q, "layout.header");
    }
    if (!X_MS.ok()) return chassis::ToGrpcStatus(X_MS.status());
    std::vector<Eigen::Vector3f> points;
    if (absl::Status s = decoder->Append(chunk.data(), &points, &pending.invalid); !s.ok()) {
      return chassis::ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(where, ": ", s.message())));
    }
    pending.received += chunk.data().size() / decoder->point_step();
    if (pending.received > settings_.max_cloud_points) {
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          absl::StrCat("the cloud passes ", settings_.max_cloud_points,
                                       " points (perception.max_cloud_points); nothing was inserted"));
    }
    const Eigen::Isometry3f X = X_MS->cast<float>();
    for (Eigen::Vector3f& p : points) p = X * p;
    if (self_filter_) pending.self_filtered += self_filter_->Filter(*q, &points);
    pending.p_M.insert(pending.p_M.end(), points.begin(), points.end());
    ++index;
  } while (reader->Read(&chunk));
  if (layout.width() > 0 && layout.height() > 0 &&
      pending.received != static_cast<uint64_t>(layout.width()) * layout.height()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("the chunks hold ", pending.received, " points but the layout says width ",
                                     layout.width(), " x height ", layout.height()));
  }
  std::lock_guard lock(map_mutex_);
  absl::StatusOr<uint64_t> outside = map_->Insert(pending.p_M, pending.stamp_ns != 0 ? pending.stamp_ns : NowNs());
  if (!outside.ok()) return chassis::ToGrpcStatus(outside.status());
  response->set_points_received(pending.received);
  response->set_points_inserted(pending.p_M.size() - *outside);
  response->set_points_self_filtered(pending.self_filtered);
  response->set_points_invalid(pending.invalid);
  FillMapInfo(response->mutable_map());
  return grpc::Status::OK;
}

absl::StatusOr<perception::CastResult> PerceptionService::Cast(const Eigen::Vector3d& o_M, const Eigen::Vector3d& d_M,
                                                               v1::CastRayRequest::Mode mode, uint32_t min_points,
                                                               double resolution) {
  std::lock_guard lock(map_mutex_);
  return perception::CastRay(*map_, o_M, d_M,
                             {.mode = ModeOf(mode), .min_points = min_points == 0 ? 5 : static_cast<int>(min_points),
                              .resolution_m = resolution});
}

void PerceptionService::FillCast(const perception::CastResult& result, v1::CastRayResponse* response) const {
  chassis::ToProto(result.p_MPoi_M, response->mutable_poi());
  response->set_frame_id(settings_.map_frame);
  response->set_distance_m(result.distance_m);
  response->set_confidence(result.confidence);
  response->set_voxels_crossed(result.voxels_crossed);
  response->set_voxels_rejected(result.voxels_rejected);
  response->set_points_in_voxel(result.points_in_voxel);
}

grpc::Status PerceptionService::CastRay(grpc::ServerContext*, const v1::CastRayRequest* request,
                                        v1::CastRayResponse* response) {
  const std::string& frame = request->ray().header().frame_id();
  if (!frame.empty() && frame != settings_.map_frame) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, absl::StrCat("ray.header.frame_id '", frame,
                                                                  "': the map is in '", settings_.map_frame, "'"));
  }
  absl::StatusOr<Eigen::Vector3d> o = chassis::FromProto(request->ray().origin(), "ray.origin");
  absl::StatusOr<Eigen::Vector3d> d = chassis::FromProto(request->ray().direction(), "ray.direction");
  if (!o.ok()) return chassis::ToGrpcStatus(o.status());
  if (!d.ok()) return chassis::ToGrpcStatus(d.status());
  absl::StatusOr<perception::CastResult> result =
      Cast(*o, *d, request->mode(), request->min_points(), request->resolution_m());
  if (!result.ok()) return chassis::ToGrpcStatus(result.status());
  FillCast(*result, response);
  return grpc::Status::OK;
}

grpc::Status PerceptionService::Refine(grpc::ServerContext*, const v1::RefineRequest* request,
                                       v1::CastRayResponse* response) {
  absl::StatusOr<perception::CameraModel> camera =
      CameraFor(request->has_camera_info() ? &request->camera_info() : nullptr, request->camera_id());
  if (!camera.ok()) return chassis::ToGrpcStatus(camera.status());
  absl::StatusOr<Eigen::Vector3d> ray_C = camera->PixelToRay(Eigen::Vector2d(request->pixel().u(), request->pixel().v()));
  if (!ray_C.ok()) return chassis::ToGrpcStatus(ray_C.status());
  if (!request->has_x_map_camera()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "X_map_camera (the camera pose at capture time) is required");
  }
  const std::string& frame = request->x_map_camera().header().frame_id();
  if (!frame.empty() && frame != settings_.map_frame) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, absl::StrCat("X_map_camera.header.frame_id '", frame,
                                                                  "': the map is in '", settings_.map_frame, "'"));
  }
  absl::StatusOr<Eigen::Isometry3d> X_MC = chassis::FromProto(request->x_map_camera().transform(), "X_map_camera");
  if (!X_MC.ok()) return chassis::ToGrpcStatus(X_MC.status());
  absl::StatusOr<perception::CastResult> result =
      Cast(X_MC->translation(), X_MC->linear() * *ray_C, request->mode(), request->min_points(), 0.0);
  if (!result.ok()) return chassis::ToGrpcStatus(result.status());
  FillCast(*result, response);
  return grpc::Status::OK;
}

grpc::Status PerceptionService::ClearMap(grpc::ServerContext*, const v1::ClearMapRequest*, v1::ClearMapResponse*) {
  std::lock_guard lock(map_mutex_);
  map_->Clear();
  return grpc::Status::OK;
}

grpc::Status PerceptionService::GetMapInfo(grpc::ServerContext*, const v1::GetMapInfoRequest*, v1::MapInfo* info) {
  std::lock_guard lock(map_mutex_);
  FillMapInfo(info);
  return grpc::Status::OK;
}

grpc::Status PerceptionService::GetOccupiedVoxels(grpc::ServerContext*, const v1::GetOccupiedVoxelsRequest* request,
                                                 v1::VoxelSet* voxels) {
  std::lock_guard lock(map_mutex_);
  voxels->set_frame_id(settings_.map_frame);
  voxels->set_resolution_m(map_->options().resolution_m);
  for (const Eigen::Vector3d& c : map_->OccupiedVoxels(request->min_points() == 0 ? 5 : request->min_points())) {
    chassis::ToProto(c, voxels->add_centers());
  }
  return grpc::Status::OK;
}

void PerceptionService::FillMapInfo(v1::MapInfo* info) const {
  const perception::MapStats stats = map_->Stats();
  info->set_frame_id(settings_.map_frame);
  info->set_resolution_m(stats.resolution_m);
  info->set_points(stats.points);
  info->set_occupied_voxels(stats.occupied_voxels);
  info->set_scans(stats.scans);
  info->set_newest_scan_stamp_ns(stats.newest_scan_stamp_ns);
  chassis::ToProto(stats.min_bound, info->mutable_min_bound());
  chassis::ToProto(stats.max_bound, info->mutable_max_bound());
}

}  // namespace designate::perception_service
