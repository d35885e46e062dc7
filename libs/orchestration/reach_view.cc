#include "libs/orchestration/reach_view.h"

#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "libs/camera/camera_model.h"

namespace designate::orchestration {
namespace {

// The arm's reach in B, the ground, and the base's drive: what classes a surface point.
struct ReachModelB {
  RobotBounds bounds;
  std::optional<MobileBaseInfo> base;
};

// Within the base's longest drive plus the arm's horizontal reach at the point's height: the
// workspace sphere's centre moves with the base, parallel to the ground.
bool WithinApproach(const ReachModelB& model, const Eigen::Vector3d& p_BoP_B) {
  if (!model.base) return false;
  const Eigen::Vector3d n = model.bounds.ground_normal_B.normalized();
  const Eigen::Vector3d d = p_BoP_B - model.bounds.workspace_center_B;
  const double up = d.dot(n);
  const double r = model.bounds.workspace_radius_m;
  if (std::abs(up) >= r) return false;
  const double horizontal = (d - up * n).norm();
  return horizontal <= model.base->max_drive_m + std::sqrt(r * r - up * up);
}

// The ray's first surface: the map's voxel, else the ground ahead. Counts map hits.
absl::StatusOr<std::optional<Eigen::Vector3d>> Surface(const Ray& ray_B, const Ray& ray_M,
                                                       const Eigen::Isometry3d& X_BM,
                                                       const RobotBounds& bounds,
                                                       double max_range_m, Perception& perception,
                                                       int* on_map) {
  absl::StatusOr<CastOutcome> cast = perception.CastRay(ray_M, CastMode::kPaper);
  if (!cast.ok()) return cast.status();
  if (cast->hit) {
    ++*on_map;
    return std::optional<Eigen::Vector3d>(X_BM * cast->hit->p_FoPoi_F);
  }
  const Eigen::Vector3d& n = bounds.ground_normal_B;
  const double along = n.dot(ray_B.direction);
  if (std::abs(along) < 1e-9) return std::optional<Eigen::Vector3d>();
  const double t = n.dot(bounds.ground_point_B - ray_B.origin) / along;
  if (t <= 0 || t > max_range_m) return std::optional<Eigen::Vector3d>();
  return std::optional<Eigen::Vector3d>(ray_B.origin + t * ray_B.direction);
}

}  // namespace

const char* ReachName(Reach reach) {
  switch (reach) {
    case Reach::kNoSurface:
      return "NO_SURFACE";
    case Reach::kNow:
      return "NOW";
    case Reach::kAfterApproach:
      return "AFTER_APPROACH";
    case Reach::kBeyond:
      return "BEYOND";
  }
  return "?";
}

absl::Status ReachViewOptions::Validate() const {
  if (columns < 1 || columns > kMaxReachColumns || rows < 1 || rows > kMaxReachRows) {
    return absl::InvalidArgumentError(absl::StrCat("a reach grid is 1 to ", kMaxReachColumns,
                                                   " columns by 1 to ", kMaxReachRows,
                                                   " rows, got ", columns, " x ", rows));
  }
  if (!std::isfinite(standoff_m) || standoff_m < 0 || standoff_m > kMaxStandoffM) {
    return absl::InvalidArgumentError(absl::StrCat("standoff_m must be in [0, ", kMaxStandoffM,
                                                   "] (0: the default), got ", standoff_m));
  }
  if (!std::isfinite(max_range_m) || max_range_m <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_range_m must be positive, got ", max_range_m));
  }
  return absl::OkStatus();
}

absl::StatusOr<ReachView> ComputeReachView(const std::string& camera_id, const RobotContext& robot,
                                           const ReachViewOptions& options,
                                           const DesignationOptions& designation,
                                           const DesignationPorts& ports,
                                           const CancelFn& cancelled) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (ports.devices == nullptr || ports.perception == nullptr || ports.kinematics == nullptr ||
      robot.history == nullptr) {
    return absl::InternalError("ComputeReachView: a port or the joint history is missing");
  }
  absl::StatusOr<CameraView> camera = ports.devices->GetCamera(camera_id);
  if (!camera.ok()) return camera.status();
  absl::StatusOr<camera::CameraModel> model = camera::CameraModel::Create(camera->calibration);
  if (!model.ok()) return model.status();
  absl::StatusOr<JointState> now = ports.devices->GetJointState(0);
  if (!now.ok()) return now.status();
  (void)robot.history->AddJointState(now->stamp_ns, now->names, now->positions);
  const std::string& map_frame = robot.map_frame.empty() ? robot.base_frame : robot.map_frame;
  absl::StatusOr<Eigen::Isometry3d> X_BC =
      LookupPose(robot, robot.base_frame, camera->frame_id, now->stamp_ns);
  absl::StatusOr<Eigen::Isometry3d> X_BM =
      LookupPose(robot, robot.base_frame, map_frame, now->stamp_ns);
  if (!X_BC.ok()) return X_BC.status();
  if (!X_BM.ok()) return X_BM.status();

  const ReachModelB reach{.bounds = robot.bounds, .base = robot.base};
  const double standoff_m = options.standoff_m == 0 ? designation.standoff_m : options.standoff_m;
  const JointState current = ArmJoints(*now, robot.arm_joint_names);
  ReachView view{.camera_id = camera->camera_id,
                 .width = model->width(),
                 .height = model->height(),
                 .columns = options.columns,
                 .rows = options.rows,
                 .stamp_ns = now->stamp_ns};
  view.cells.reserve(static_cast<size_t>(options.columns * options.rows));
  const Eigen::Isometry3d X_MB = X_BM->inverse();
  for (int row = 0; row < options.rows; ++row) {
    if (cancelled && cancelled()) return absl::CancelledError("the reach view was cancelled");
    for (int column = 0; column < options.columns; ++column) {
      const Eigen::Vector2d pixel((column + 0.5) * view.width / options.columns,
                                  (row + 0.5) * view.height / options.rows);
      absl::StatusOr<Eigen::Vector3d> ray_C = model->PixelToRay(pixel);
      if (!ray_C.ok()) return ray_C.status();
      const Ray ray_B{.frame_id = robot.base_frame,
                      .origin = X_BC->translation(),
                      .direction = (X_BC->linear() * *ray_C).normalized()};
      const Ray ray_M{.frame_id = map_frame,
                      .origin = X_MB * ray_B.origin,
                      .direction = X_MB.linear() * ray_B.direction};
      absl::StatusOr<std::optional<Eigen::Vector3d>> surface =
          Surface(ray_B, ray_M, *X_BM, robot.bounds, options.max_range_m, *ports.perception,
                  &view.cells_on_map);
      if (!surface.ok()) return surface.status();
      Reach reach_of = Reach::kNoSurface;
      if (surface->has_value()) {
        const Eigen::Vector3d& p_B = **surface;
        bool now_reachable = false;
        if ((p_B - robot.bounds.workspace_center_B).norm() <=
            robot.bounds.workspace_radius_m + standoff_m) {
          ++view.ik_checks;
          absl::StatusOr<bool> ik = HasIkSolution(*ports.kinematics, p_B, standoff_m, current);
          if (!ik.ok()) return ik.status();
          now_reachable = *ik;
        }
        reach_of = now_reachable                ? Reach::kNow
                   : WithinApproach(reach, p_B) ? Reach::kAfterApproach
                                                : Reach::kBeyond;
      }
      view.reachable_now += reach_of == Reach::kNow;
      view.after_approach += reach_of == Reach::kAfterApproach;
      view.cells.push_back(reach_of);
    }
  }
  return view;
}

}  // namespace designate::orchestration
