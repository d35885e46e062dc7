#include "proto/wire/pipeline.h"

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"

namespace designate::wire {
namespace {

Eigen::Vector3d Vec(const v1::Point& p) { return {p.x(), p.y(), p.z()}; }

void ToProto(const geometry::Pose2d& pose, v1::Pose2D* out) {
  out->set_x(pose.x);
  out->set_y(pose.y);
  out->set_yaw(pose.yaw);
}

}  // namespace

orchestration::JointState FromProto(const v1::JointState& joints) {
  return {.stamp_ns = joints.header().stamp_ns(),
          .names = {joints.name().begin(), joints.name().end()},
          .positions = {joints.position().begin(), joints.position().end()}};
}

void ToProto(const orchestration::JointState& joints, v1::JointState* out) {
  out->mutable_header()->set_stamp_ns(joints.stamp_ns);
  for (size_t i = 0; i < joints.names.size() && i < joints.positions.size(); ++i) {
    out->add_name(joints.names[i]);
    out->add_position(joints.positions[i]);
  }
}

orchestration::Trajectory FromProto(const v1::JointTrajectory& trajectory) {
  orchestration::Trajectory out{
      .joint_names = {trajectory.joint_names().begin(), trajectory.joint_names().end()}};
  for (const v1::JointTrajectoryPoint& p : trajectory.points()) {
    out.points.push_back({.positions = {p.positions().begin(), p.positions().end()},
                          .velocities = {p.velocities().begin(), p.velocities().end()},
                          .time_from_start_ns = p.time_from_start_ns()});
  }
  return out;
}

void ToProto(const orchestration::Trajectory& trajectory, v1::JointTrajectory* out) {
  for (const std::string& name : trajectory.joint_names) out->add_joint_names(name);
  for (const orchestration::TrajectoryPoint& p : trajectory.points) {
    v1::JointTrajectoryPoint* point = out->add_points();
    for (double q : p.positions) point->add_positions(q);
    for (double v : p.velocities) point->add_velocities(v);
    point->set_time_from_start_ns(p.time_from_start_ns);
  }
}

void ToProto(const orchestration::Ray& ray, v1::Ray* out) {
  out->mutable_header()->set_frame_id(ray.frame_id);
  ToProto(ray.origin, out->mutable_origin());
  ToProto(ray.direction, out->mutable_direction());
}

absl::StatusOr<orchestration::Ray> FromProto(const v1::Ray& ray, absl::string_view field) {
  absl::StatusOr<Eigen::Vector3d> origin = FromProto(ray.origin(), absl::StrCat(field, ".origin"));
  if (!origin.ok()) return origin.status();
  absl::StatusOr<Eigen::Vector3d> direction =
      FromProto(ray.direction(), absl::StrCat(field, ".direction"));
  if (!direction.ok()) return direction.status();
  return orchestration::Ray{
      .frame_id = ray.header().frame_id(), .origin = *origin, .direction = *direction};
}

void ToProto(const orchestration::RangeSensorInfo& sensor, v1::RangeSensorInfo* out) {
  out->set_id(sensor.id);
  out->set_kind(ToProto(sensor.kind));
  out->set_frame_id(sensor.frame_id);
  out->set_mount_link(sensor.mount_link);
  ToProto(sensor.X_LS, out->mutable_mount());
  ToProto(sensor.view, out->mutable_view());
}

absl::StatusOr<orchestration::RangeSensorInfo> FromProto(const v1::RangeSensorInfo& sensor) {
  const std::string field = absl::StrCat("range sensor '", sensor.id(), "'");
  absl::StatusOr<Eigen::Isometry3d> X_LS = FromProto(sensor.mount(), field + " mount");
  if (!X_LS.ok()) return X_LS.status();
  absl::StatusOr<geometry::SensorKind> kind = FromProto(sensor.kind(), field + " kind");
  if (!kind.ok()) return kind.status();
  orchestration::RangeSensorInfo out{.id = sensor.id(),
                                     .kind = *kind,
                                     .frame_id = sensor.frame_id(),
                                     .mount_link = sensor.mount_link(),
                                     .X_LS = *X_LS};
  // A swept 2D sensor's view is its sweep: it may come without one.
  if (out.kind != geometry::SensorKind::kSwept2d || sensor.has_view()) {
    absl::StatusOr<geometry::FieldOfView> view = FromProto(sensor.view(), field + " view");
    if (!view.ok()) return view.status();
    out.view = *view;
  }
  if (absl::Status s = out.Validate(); !s.ok()) {
    return absl::FailedPreconditionError(absl::StrCat(field, ": ", s.message()));
  }
  return out;
}

absl::StatusOr<orchestration::MobileBaseInfo> FromProto(const v1::MobileBaseInfo& base) {
  orchestration::MobileBaseInfo out{
      .id = base.id(),
      .odom_frame = base.odom_frame(),
      .base_link = base.base_link(),
      .joint_names = {base.joint_names().begin(), base.joint_names().end()},
      .limits = {.max_speed_mps = base.max_speed_mps(),
                 .max_yaw_rate_rps = base.max_yaw_rate_rps(),
                 .max_acceleration_mps2 = base.max_acceleration_mps2(),
                 .max_yaw_acceleration_rps2 = base.max_yaw_acceleration_rps2()},
      .max_drive_m = base.max_drive_m()};
  for (const v1::Point2D& corner : base.footprint())
    out.footprint.emplace_back(corner.x(), corner.y());
  if (absl::Status s = out.Validate(); !s.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the robot description's base '", base.id(), "': ", s.message()));
  }
  return out;
}

absl::StatusOr<orchestration::PoiEstimate> FromProto(const v1::EstimatePoiResponse& estimate,
                                                     const std::string& frame_id) {
  absl::StatusOr<orchestration::EstimateSource> source =
      FromProto(estimate.source(), "estimate source");
  if (!source.ok()) return source.status();
  return orchestration::PoiEstimate{.frame_id = frame_id,
                                    .p_FoPoi_F = Vec(estimate.poi()),
                                    .distance_m = estimate.distance_m(),
                                    .source = *source,
                                    .segment_valid = estimate.segment_valid(),
                                    .segment_near_m = estimate.segment_near_m(),
                                    .segment_far_m = estimate.segment_far_m()};
}

void ToProto(const orchestration::PoiEstimate& estimate, v1::EstimatePoiResponse* out) {
  ToProto(estimate.p_FoPoi_F, out->mutable_poi());
  out->set_distance_m(estimate.distance_m);
  out->set_source(ToProto(estimate.source));
  out->set_segment_valid(estimate.segment_valid);
  out->set_segment_near_m(estimate.segment_near_m);
  out->set_segment_far_m(estimate.segment_far_m);
}

orchestration::ScanPlan FromProto(const v1::PlanScanResponse& window) {
  return orchestration::ScanPlan{.pan = window.pan(),
                                 .tilt_center = window.tilt_center(),
                                 .tilt_range = window.tilt_range(),
                                 .clamped = window.clamped(),
                                 .aim = window.aim(),
                                 .message = window.message()};
}

orchestration::CastOutcome FromProto(const v1::CastRayResponse& cast) {
  if (!cast.found()) return orchestration::CastOutcome{.miss_reason = cast.message()};
  const v1::PoiQuality& quality = cast.quality();
  return orchestration::CastOutcome{
      .hit = orchestration::Hit{.frame_id = cast.frame_id(),
                                .p_FoPoi_F = Vec(cast.poi()),
                                .distance_m = cast.distance_m(),
                                .confidence = cast.confidence(),
                                .refined = quality.refined(),
                                .fit_rms_m = quality.fit_rms_m(),
                                .incidence_rad = quality.incidence_rad(),
                                .points_fitted = static_cast<int>(quality.points_fitted()),
                                .passed_m = quality.passed_m()}};
}

orchestration::VoxelSet FromProto(const v1::VoxelSet& voxels) {
  orchestration::VoxelSet out{.frame_id = voxels.frame_id(), .resolution_m = voxels.resolution_m()};
  out.centers.reserve(voxels.centers_size());
  for (const v1::Point& p : voxels.centers()) out.centers.push_back(Vec(p));
  return out;
}

void ToProto(const orchestration::VoxelSet& voxels, v1::VoxelSet* out) {
  out->set_frame_id(voxels.frame_id);
  out->set_resolution_m(voxels.resolution_m);
  for (const Eigen::Vector3d& p : voxels.centers) ToProto(p, out->add_centers());
}

void ToProto(const Eigen::Vector3d& p_FoP_F, const std::string& frame_id, v1::PointStamped* out) {
  out->mutable_header()->set_frame_id(frame_id);
  ToProto(p_FoP_F, out->mutable_point());
}

void ToProto(const orchestration::ApproachPlan& plan, v1::Approach* out) {
  out->set_forward_m(plan.displacement.x());
  out->set_left_m(plan.displacement.y());
  out->set_heading_rad(plan.displacement.z());
  out->set_distance_m(plan.distance_m);
  out->set_drive_time_s(plan.drive_time_s);
  ToProto(plan.goal, out->mutable_goal());
  out->set_driven(plan.driven);
  for (const geometry::Pose2d& via : plan.via) ToProto(via, out->add_via());
  for (const Eigen::Vector3d& p_B : plan.outline_B) ToProto(p_B, out->add_outline());
  for (const Eigen::Vector3d& p_B : plan.route_B) ToProto(p_B, out->add_route());
}

void ToProto(const orchestration::DesignationResult& r, const std::string& base_frame,
             v1::DesignateResult* out) {
  // Filled afresh each time (at DONE and at the end): repeated fields must not accumulate.
  const std::string designation_id = out->designation_id();
  out->Clear();
  out->set_designation_id(designation_id);
  if (r.camera) {
    ToProto(r.camera->calibration, out->mutable_camera_info());
    out->mutable_camera_info()->mutable_header()->set_frame_id(r.camera->frame_id);
    v1::TransformStamped* pose = out->mutable_camera_pose();
    pose->mutable_header()->set_frame_id(base_frame);
    pose->mutable_header()->set_stamp_ns(r.camera_stamp_ns);
    pose->set_child_frame_id(r.camera->frame_id);
    ToProto(r.X_BC, pose->mutable_transform());
  }
  if (r.p_BoEstimate_B) ToProto(*r.p_BoEstimate_B, base_frame, out->mutable_estimated_poi());
  if (r.refined) {
    ToProto(r.refined->p_FoPoi_F, r.refined->frame_id, out->mutable_refined_poi());
    v1::PoiQuality* quality = out->mutable_poi_quality();
    quality->set_refined(r.refined->refined);
    quality->set_fit_rms_m(r.refined->fit_rms_m);
    quality->set_incidence_rad(r.refined->incidence_rad);
    quality->set_points_fitted(r.refined->points_fitted);
    quality->set_confidence(r.refined->confidence);
    quality->set_passed_m(r.refined->passed_m);
  }
  if (r.X_BG) ToProto(*r.X_BG, out->mutable_goal_pose());
  if (r.joint_solution) ToProto(*r.joint_solution, out->mutable_joint_solution());
  out->set_ik_mode(r.ik_mode);
  if (!r.path.points.empty()) ToProto(r.path, out->mutable_path());
  out->set_executed(r.executed);
  out->set_swept(r.swept);
  if (r.approach) ToProto(*r.approach, out->mutable_approach());
  if (r.sensor) {
    out->set_sensor_id(r.sensor->id);
    out->set_sensor_kind(ToProto(r.sensor->kind));
  }
  for (const orchestration::StageTime& t : r.stage_times) {
    v1::StageTime* time = out->add_stage_times();
    time->set_stage(ToProto(t.stage));
    time->set_device_time_ns(t.device_ns);
    time->set_compute_time_ns(t.compute_ns);
  }
}

}  // namespace designate::wire
