#pragma once

// The three services the Designate pipeline drives, as the pipeline sees them: the devices (the
// hardware gateway), perception and kinematics. Each is a small interface over plain C++ types;
// services/orchestrator implements them over gRPC, and tests/orchestration over fakes, so every
// decision of the pipeline (designation.h) is tested without a server.
//
// Frames and units: B is the arm's base frame (the SPEC's base frame); points and poses are in B
// unless a frame_id says otherwise; SI units; stamps are integer nanoseconds on the robot's clock.
//
// Errors: every call returns the canonical code the service answered, with a message that names
// the service ("gateway: ...", "perception: ...", "kinematics: ..."). Outcomes the pipeline must
// branch on (a ray that hits nothing, a planner that found no path) are values, not errors.
//
// Thread safety: one designation uses its ports from one thread; implementations need not be
// thread-safe. Lifetimes: the pipeline borrows ports for one designation and keeps no pointer.

#include <Eigen/Geometry>
#include <any>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/camera/camera_model.h"
#include "libs/geometry/planar_drive.h"
#include "libs/geometry/sensor_view.h"
#include "libs/kinematics/plan_outcome.h"

namespace designate::orchestration {

/// True once the designation should stop (the client went away, cancelled, or a Stop came).
/// Ports may poll it from a thread of their own while they wait on a device or a peer, so it
/// must be thread-safe.
using CancelFn = std::function<bool()>;

struct JointState {
  int64_t stamp_ns = 0;  // when the positions held.
  std::vector<std::string> names;
  std::vector<double> positions;  // radians or metres, one per name.
};

struct TrajectoryPoint {
  std::vector<double> positions;   // one per joint name.
  std::vector<double> velocities;  // empty, or one per joint name.
  int64_t time_from_start_ns = 0;
};

/// A timed joint path (trajectory_msgs/JointTrajectory's content).
struct Trajectory {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;
  double duration_s() const {
    return points.empty() ? 0.0 : points.back().time_from_start_ns * 1e-9;
  }
};

/// A camera as the devices describe it: its optical frame and calibration.
struct CameraView {
  std::string camera_id;
  std::string frame_id;  // the optical frame (+z forward, +x right, +y down).
  camera::CameraCalibration calibration;
};

/// A ray in frame_id (F): origin p_FoO_F and unit direction, both in F.
struct Ray {
  std::string frame_id;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

/// The workspace sphere and ground plane of SPEC step 4, in B.
struct RobotBounds {
  Eigen::Vector3d workspace_center_B = Eigen::Vector3d::Zero();
  double workspace_radius_m = 0;
  /// The arm's padded geometry lies within this distance of the workspace centre (0: unknown);
  /// PLAN asks the map for its voxels within it only.
  double collision_radius_m = 0;
  Eigen::Vector3d ground_point_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d ground_normal_B = Eigen::Vector3d::UnitZ();
};

enum class EstimateSource { kSphere, kGround, kReachFallback };
const char* EstimateSourceName(EstimateSource source);

/// SPEC step 4: the POI estimate along the ray, and the ray's segment inside the sphere. F is
/// the frame named by frame_id: the ray's.
struct PoiEstimate {
  std::string frame_id;
  Eigen::Vector3d p_FoPoi_F = Eigen::Vector3d::Zero();
  double distance_m = 0;  // along the ray.
  EstimateSource source = EstimateSource::kSphere;
  bool segment_valid = false;
  double segment_near_m = 0, segment_far_m = 0;  // along the ray.
};

/// A 3D sensor as the devices describe it (designate.v1.RangeSensorInfo).
struct RangeSensorInfo {
  std::string id;
  geometry::SensorKind kind = geometry::SensorKind::kSwept2d;
  std::string frame_id;    // the frame its points are in.
  std::string mount_link;  // the URDF link that frame is fixed to.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  geometry::FieldOfView view;

  /// INVALID_ARGUMENT naming the field: an empty id, frame or mount link, a mount that is not a
  /// finite rigid transform, or (for every kind but swept_2d, whose view is its sweep) a field of
  /// view that is not FieldOfView::Valid().
  absl::Status Validate() const;
};

/// How to cover the ray with one sensor (radians): where to point it, whether to, and for a swept
/// sensor the tilt range to sweep, with what was decided. (Perception's ScanWindow is the planned
/// tilt interval at a pan; the gateway's SweepWindow is what one sweep is told to cover.)
struct ScanPlan {
  double pan = 0, tilt_center = 0, tilt_range = 0;
  bool clamped = false;       // the window was cut at a tilt limit.
  bool aim = true;            // false: the sensor sees the segment where it is.
  std::string message;        // what was decided ("depth_camera already sees the segment").
  int64_t not_before_ns = 0;  // a frame sensor's frame starts no earlier (the click); 0: now.
  // Instead of the angles: point at this point (in B) and cover extent_m around it.
  std::optional<Eigen::Vector3d> look_at_B;
  double extent_m = 0;
};

/// A planar mobile base as the devices describe it (designate.v1.MobileBaseInfo).
struct MobileBaseInfo {
  std::string id, odom_frame, base_link;
  std::vector<std::string> joint_names;    // x, y, yaw.
  std::vector<Eigen::Vector2d> footprint;  // in base_link, m.
  geometry::BaseLimits limits;
  double max_drive_m = 0;
  /// INVALID_ARGUMENT saying what is missing: both frames, three joints, a footprint of three or
  /// more finite corners, positive finite limits and drive.
  absl::Status Validate() const;
};

/// The point a ray cast found. F is the frame named by frame_id: the cast ray's (perception's
/// map frame), or B once the pipeline has re-expressed it there.
struct Hit {
  std::string frame_id;
  Eigen::Vector3d p_FoPoi_F = Eigen::Vector3d::Zero();
  double distance_m = 0;  // along the ray.
  double confidence = 0;  // 0..1 (refined mode).
  // Refined mode: whether a surface was fitted (else the paper point), and the fit's quality.
  bool refined = false;
  double fit_rms_m = 0, incidence_rad = 0;
  int points_fitted = 0;
  double passed_m = 0;  // how far beyond the first points along the ray the surface was found.
};

/// A ray cast's outcome: a hit, or why there is none (nothing along the ray, an empty map).
struct CastOutcome {
  std::optional<Hit> hit;
  std::string miss_reason;
};
enum class CastMode { kPaper, kRefined };

/// A piece of a scan in the devices' own encoding (over gRPC a designate.v1.PointCloud). The
/// pipeline forwards chunks from Devices::Scan to a MapWriter without looking inside.
using ScanChunk = std::any;

struct InsertSummary {
  uint64_t points_received = 0, points_inserted = 0, points_self_filtered = 0;
  uint64_t points_invalid = 0;  // NaN or infinite.
  uint64_t points_outside = 0;  // beyond the map's bounds.
};

/// An insertion into perception's map, open until Finish.
class MapWriter {
 public:
  virtual ~MapWriter() = default;
  /// False when the insertion broke; Finish then says why.
  virtual bool Write(ScanChunk chunk) = 0;
  virtual absl::StatusOr<InsertSummary> Finish() = 0;
};

/// Occupied voxel centres of the map (the planner's environment).
struct VoxelSet {
  std::string frame_id;
  double resolution_m = 0;
  std::vector<Eigen::Vector3d> centers;
};

/// A ball of the map (its frame): the voxels whose cube reaches into it. Radius 0: the whole map.
struct MapRegion {
  Eigen::Vector3d p_MoC_M = Eigen::Vector3d::Zero();
  double radius_m = 0;
};

struct IkSolutions {
  std::vector<JointState> solutions;  // nearest to the current joints first.
  std::vector<double> distances;      // SPEC s(q) of each.
  std::string mode;                   // "6D" or "5D".
};

/// The planner's outcomes are the kinematics library's (OMPL's PlannerStatus).
using kinematics::PlanOutcome;
using kinematics::PlanOutcomeName;

struct PathRequest {
  JointState start, goal;
  const VoxelSet* voxels = nullptr;  // not owned.
  Eigen::Vector3d allowed_zone_center_B = Eigen::Vector3d::Zero();
  double allowed_zone_radius_m = 0;
  double max_planning_time_s = 0;
  bool stop_at_corners = false;  // rest at every corner instead of blending (path_timing.h).
};

/// A planner's answer: the trajectory only when the outcome is kExact.
struct PathPlan {
  PlanOutcome outcome = PlanOutcome::kTimeout;
  std::string message;
  Trajectory trajectory;
};

/// The hardware gateway.
class Devices {
 public:
  virtual ~Devices() = default;
  /// The camera `camera_id` (empty: the first). NOT_FOUND for an unknown camera.
  virtual absl::StatusOr<CameraView> GetCamera(const std::string& camera_id) = 0;
  /// Every joint, PTU included: now (stamp_ns 0), or at a past stamp from the device layer's
  /// own history (OUT_OF_RANGE when it keeps nothing from then).
  virtual absl::StatusOr<JointState> GetJointState(int64_t stamp_ns) = 0;
  /// Points the pan-tilt unit; the device time it took (ns).
  virtual absl::StatusOr<int64_t> Aim(double pan, double tilt) = 0;
  /// Takes the sensor `sensor_id`'s data over `window` (a sweep, or one frame) into `map`, chunk
  /// by chunk; the device time it took (ns). Stops early once `cancelled` is true.
  virtual absl::StatusOr<int64_t> Scan(const std::string& sensor_id, const ScanPlan& window,
                                       MapWriter& map, const CancelFn& cancelled) = 0;
  /// Moves the arm along `trajectory`, calling `progress` with the fraction done; true when the
  /// end was reached. Stops the arm once `cancelled` is true.
  virtual absl::StatusOr<bool> Execute(const Trajectory& trajectory,
                                       const std::function<void(double)>& progress,
                                       const CancelFn& cancelled) = 0;
  /// Drives the mobile base to `goal` (base_link in the odometry frame), calling `progress` with
  /// the fraction done; the base stops once `progress` returns false (the call then answers
  /// CANCELLED) or `cancelled` is true. The device time it took (ns). Devices without a base
  /// answer UNIMPLEMENTED.
  virtual absl::StatusOr<int64_t> DriveBase(const geometry::Pose2d& goal,
                                            const std::function<bool(double)>& progress,
                                            const CancelFn& cancelled) {
    (void)goal, (void)progress, (void)cancelled;
    return absl::UnimplementedError("these devices have no mobile base");
  }
};

/// The perception service: rays, estimates, the map.
class Perception {
 public:
  virtual ~Perception() = default;
  /// The ray through `pixel` of `camera` posed at X_BC, in frame `base_frame`.
  virtual absl::StatusOr<Ray> PixelToRay(const CameraView& camera, const Eigen::Vector2d& pixel,
                                         const Eigen::Isometry3d& X_BC,
                                         const std::string& base_frame) = 0;
  virtual absl::StatusOr<PoiEstimate> EstimatePoi(const Ray& ray, const RobotBounds& bounds) = 0;
  /// How `sensor` covers the ray's reachable segment from the joints `now` (ptu_joint_names:
  /// pan, tilt; empty without a PTU). FAILED_PRECONDITION when it cannot (outside its view).
  virtual absl::StatusOr<ScanPlan> PlanScan(const Ray& ray, const PoiEstimate& estimate,
                                            const JointState& now, const RangeSensorInfo& sensor,
                                            const std::vector<std::string>& ptu_joint_names) = 0;
  virtual absl::StatusOr<CastOutcome> CastRay(const Ray& ray, CastMode mode) = 0;
  virtual absl::StatusOr<std::unique_ptr<MapWriter>> BeginInsert() = 0;
  virtual absl::StatusOr<VoxelSet> GetOccupiedVoxels(const MapRegion& within) = 0;
  /// The newest scan's stamp in the map (robot clock, ns; 0 for an empty map): a continuous_3d
  /// sensor's stream feeds the map without the pipeline asking.
  virtual absl::StatusOr<int64_t> NewestScanStamp() = 0;
};

/// The kinematics service, with the arm already loaded.
class Kinematics {
 public:
  virtual ~Kinematics() = default;
  /// X_BG: the end effector's goal pose `standoff_m` off the POI (SPEC step 9).
  virtual absl::StatusOr<Eigen::Isometry3d> ComputeGoalPose(const Eigen::Vector3d& p_BoPoi_B,
                                                            double standoff_m) = 0;
  /// Every IK solution of X_BG, nearest to `current` first; OUT_OF_RANGE when there is none.
  virtual absl::StatusOr<IkSolutions> SolveIk(const Eigen::Isometry3d& X_BG,
                                              const JointState& current) = 0;
  /// A collision-checked path; the search stops (CANCELLED) soon after `cancelled` is true.
  virtual absl::StatusOr<PathPlan> PlanPath(const PathRequest& request,
                                            const CancelFn& cancelled) = 0;
};

}  // namespace designate::orchestration
