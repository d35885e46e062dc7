#include "libs/orchestration/designation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "libs/orchestration/stage_timer.h"

namespace designate::orchestration {
namespace {

// A clicked frame may be stamped this far after the robot's clock (two machines' clocks, a
// stamp rounded up) before it is refused as a frame that cannot exist.
constexpr int64_t kFutureStampSlackNs = 1'000'000'000;

absl::Status AtStage(Stage stage, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(StageName(stage), ": ", status.message()));
}

class Run {
 public:
  Run(const DesignationRequest& request, const RobotContext& robot,
      const DesignationOptions& options, const DesignationPorts& ports, SweepMemory* sweeps,
      const std::function<void(const Event&)>& emit, const CancelFn& cancelled,
      DesignationResult* result)
      : request_(request),
        robot_(robot),
        options_(options),
        ports_(ports),
        sweeps_(sweeps),
        emit_(emit),
        cancelled_(cancelled),
        result_(result) {}

  absl::Status Go(double standoff_m) {
    for (absl::Status (Run::*stage)() : {&Run::Ray, &Run::Estimate, &Run::Acquire, &Run::Refine}) {
      if (absl::Status s = (this->*stage)(); !s.ok()) return s;
    }
    if (absl::Status s = Goal(standoff_m); !s.ok()) return s;
    if (absl::Status reach = Reach(standoff_m); !reach.ok()) {
      if (!robot_.base || !NeedsApproach(reach)) return reach;
      if (absl::Status s = Approach(standoff_m, reach); !s.ok()) return s;
      if (absl::Status s = AgainFromHere(standoff_m); !s.ok()) return s;
    }
    if (request_.execute) {
      if (absl::Status s = Move(); !s.ok()) return s;
    }
    Event done{.stage = Stage::kDone,
               .message = request_.execute ? "done: the arm is at the goal"
                                           : "done: planned, nothing moved",
               .result = result_};
    emit_(done);
    return absl::OkStatus();
  }

 private:
  void Emit(Stage stage, std::string message) {
    emit_(Event{.stage = stage, .message = std::move(message)});
  }
  absl::Status Cancelled(Stage stage) const {
    if (!cancelled_()) return absl::OkStatus();
    return AtStage(stage, absl::CancelledError("the designation was cancelled"));
  }

  // The joints now, into the history too (the camera pose at a stamp is looked up there).
  absl::StatusOr<JointState> JointsNow(Stage stage) {
    absl::StatusOr<JointState> now = ports_.devices->GetJointState(0);
    if (!now.ok()) return AtStage(stage, now.status());
    (void)robot_.history->AddJointState(now->stamp_ns, now->names, now->positions);
    return now;
  }

  // X_BC at `stamp_ns` from the joint history. A frame captured before the history begins (the
  // first click after the orchestrator started, on a frame it relayed earlier) takes the joints
  // at its stamp from the device layer's own history, which goes into ours.
  absl::StatusOr<Eigen::Isometry3d> CameraPoseAt(const std::string& frame_id, int64_t stamp_ns) {
    absl::StatusOr<Eigen::Isometry3d> X_BC =
        robot_.history->LookupTransform(robot_.base_frame, frame_id, stamp_ns);
    if (X_BC.ok() || !absl::IsOutOfRange(X_BC.status())) return X_BC;
    const std::optional<std::pair<int64_t, int64_t>> range = robot_.history->HistoryRange();
    if (!range || stamp_ns > range->second || !robot_.history->WouldKeep(stamp_ns)) {
      return X_BC;  // after the newest state, or older than the history could keep.
    }
    absl::StatusOr<JointState> then = ports_.devices->GetJointState(stamp_ns);
    if (!then.ok()) {
      return absl::Status(X_BC.status().code(),
                          absl::StrCat(X_BC.status().message(),
                                       "; the devices' history: ", then.status().message()));
    }
    if (absl::Status s =
            robot_.history->AddJointState(then->stamp_ns, then->names, then->positions);
        !s.ok()) {
      return X_BC.status();
    }
    return robot_.history->LookupTransform(robot_.base_frame, frame_id, stamp_ns);
  }

  absl::Status Ray();
  absl::Status Estimate();
  absl::Status Acquire();
  bool ExtendToTheGround();
  absl::Status ChooseSensor(ScanWindow* window);
  int64_t ClickStamp() const {
    return std::max(data_after_ns_,
                    request_.frame_stamp_ns == 0 ? now_.stamp_ns : request_.frame_stamp_ns);
  }
  absl::StatusOr<bool> CanReuse(const ScanWindow& window);
  absl::Status Aim(const ScanWindow& window, StageTimer* timer);
  absl::Status Scan(const ScanWindow& window);
  absl::Status AwaitStream();
  absl::Status Refine();
  absl::Status Goal(double standoff_m);
  absl::Status Ik();
  absl::Status Plan(double standoff_m);
  absl::StatusOr<bool> PlanTo(size_t k, double standoff_m, const VoxelSet& voxels,
                              std::string* failures);
  absl::Status Move();
  // IK and PLAN from where the robot stands.
  absl::Status Reach(double standoff_m) {
    if (absl::Status s = Ik(); !s.ok()) return s;
    return Plan(standoff_m);
  }
  // No IK solution, or no path to any: a base pose elsewhere may have one.
  static bool NeedsApproach(const absl::Status& status) {
    return status.code() == absl::StatusCode::kOutOfRange ||
           status.code() == absl::StatusCode::kAborted;
  }
  absl::Status Approach(double standoff_m, const absl::Status& from_here);
  struct Search {
    std::optional<ApproachRoute> chosen;
    std::optional<GroundMap::Verdict> refusal;  // the first candidate the map refused,
    ApproachCandidate refused;                  // which the arm could work from.
    int ik_checks = 0;
  };
  /// `reachable`: one per candidate, ReachableFrom's answer once asked (-1: not yet); the
  /// arm's IK from a pose does not change with the map, so every search of one APPROACH shares it.
  absl::StatusOr<Search> SearchApproach(const GroundMap& ground, const geometry::Pose2d& now,
                                        const std::vector<ApproachCandidate>& candidates,
                                        const Eigen::Isometry3d& X_BaseB, double standoff_m,
                                        std::vector<int8_t>* reachable);
  absl::Status LookAtUnseen(const std::vector<Eigen::Vector3d>& unseen_O,
                            const Eigen::Isometry3d& X_OB, StageTimer* timer);
  absl::Status DriveOrSuggest(const geometry::Pose2d& now, const ApproachRoute& route,
                              const std::string& here, StageTimer* timer);
  absl::StatusOr<bool> ReachableFrom(const geometry::Pose2d& pose, const Eigen::Isometry3d& X_BaseB,
                                     double standoff_m);
  absl::Status DrawingOf(const geometry::Pose2d& now, ApproachPlan* plan) const;
  absl::Status Drive(const ApproachPlan& plan, StageTimer* timer);
  std::optional<GroundMap::Verdict> BlockedAhead(const std::vector<geometry::Pose2d>& legs,
                                                 size_t leg);
  absl::StatusOr<GroundMap> GroundNow(const geometry::Pose2d& standing);
  absl::Status AgainFromHere(double standoff_m);
  // The base's pose in the odometry frame, from its joints in `joints`.
  absl::StatusOr<geometry::Pose2d> BasePose(const JointState& joints) const;
  absl::StatusOr<Eigen::Isometry3d> Lookup(Stage stage, const std::string& to,
                                           const std::string& from, int64_t stamp_ns) const;
  // The map frame M (perception's), and B's pose in it now (identity when the map is in B).
  const std::string& MapFrame() const {
    return robot_.map_frame.empty() ? robot_.base_frame : robot_.map_frame;
  }
  absl::Status UpdateMapPose(Stage stage);
  orchestration::Ray InMap(const orchestration::Ray& ray_B) const;
  Hit FromMap(Hit hit_M) const;
  std::vector<Eigen::Vector2d> Footprint() const { return robot_.base->footprint; }

  const DesignationRequest& request_;
  const RobotContext& robot_;
  const DesignationOptions& options_;
  const DesignationPorts& ports_;
  SweepMemory* sweeps_;
  const std::function<void(const Event&)>& emit_;
  const CancelFn& cancelled_;
  DesignationResult* result_;
  JointState now_;                         // every joint, at RAY.
  std::optional<RangeSensorInfo> sensor_;  // AIM's choice.
  orchestration::Ray ray_;
  PoiEstimate estimate_;
  JointState current_;  // the arm's joints, at IK.
  std::vector<JointState> solutions_;
  Eigen::Isometry3d X_MB_ = Eigen::Isometry3d::Identity();  // B in the map frame, now.
  int64_t data_after_ns_ = 0;  // after a drive: the map's data must be newer than this.
};

absl::Status Run::Ray() {
  StageTimer timer(Stage::kRay, result_);
  absl::StatusOr<CameraView> camera = ports_.devices->GetCamera(request_.camera_id);
  if (!camera.ok()) return AtStage(Stage::kRay, camera.status());
  absl::StatusOr<JointState> now = JointsNow(Stage::kRay);
  if (!now.ok()) return now.status();
  now_ = *std::move(now);
  if (request_.frame_stamp_ns > now_.stamp_ns + kFutureStampSlackNs) {
    return AtStage(Stage::kRay,
                   absl::OutOfRangeError(absl::StrCat(
                       "frame_stamp_ns ", request_.frame_stamp_ns, " is after the robot's clock (",
                       now_.stamp_ns, "): no frame was captured then")));
  }
  const int64_t stamp = ClickStamp();
  absl::StatusOr<Eigen::Isometry3d> X_BC = CameraPoseAt(camera->frame_id, stamp);
  if (!X_BC.ok()) {
    return AtStage(
        Stage::kRay,
        absl::Status(X_BC.status().code(), absl::StrCat("camera pose at the frame's capture time ",
                                                        stamp, ": ", X_BC.status().message())));
  }
  absl::StatusOr<orchestration::Ray> ray =
      ports_.perception->PixelToRay(*camera, request_.pixel, *X_BC, robot_.base_frame);
  if (!ray.ok()) return AtStage(Stage::kRay, ray.status());
  ray_ = *std::move(ray);
  if (absl::Status s = UpdateMapPose(Stage::kRay); !s.ok()) return s;
  result_->camera = *camera;
  result_->X_BC = *X_BC;
  result_->camera_stamp_ns = stamp;
  emit_(Event{.stage = Stage::kRay,
              .message = absl::StrCat(
                  "ray from camera ", request_.camera_id.empty() ? "(first)" : request_.camera_id,
                  " at pixel (", request_.pixel.x(), ", ", request_.pixel.y(), ")"),
              .ray = ray_});
  return Cancelled(Stage::kRay);
}

absl::Status Run::Estimate() {
  StageTimer timer(Stage::kEstimate, result_);
  absl::StatusOr<PoiEstimate> estimate = ports_.perception->EstimatePoi(ray_, robot_.bounds);
  if (!estimate.ok()) return AtStage(Stage::kEstimate, estimate.status());
  estimate_ = *estimate;
  result_->p_BoEstimate_B = estimate_.p_BoPoi_B;
  const bool extended = robot_.base && ExtendToTheGround();
  emit_(Event{.stage = Stage::kEstimate,
              .message = absl::StrCat("estimate ", estimate_.distance_m, " m along the ray (",
                                      EstimateSourceName(estimate_.source), ")",
                                      extended ? absl::StrCat("; the base may drive, so the "
                                                              "sensor covers the ray to ",
                                                              estimate_.segment_far_m, " m")
                                               : ""),
              .point = estimate_.p_BoPoi_B});
  return Cancelled(Stage::kEstimate);
}

// With a base, an object beyond the arm's reach is worth finding: the part of the ray the sensor
// covers runs on past the workspace sphere to where the ray meets the ground, as far as one
// drive could bring it into reach. True when it was extended.
bool Run::ExtendToTheGround() {
  const Eigen::Vector3d& n = robot_.bounds.ground_normal_B;
  const double down = n.dot(ray_.direction);
  if (!estimate_.segment_valid || down >= -1e-6) return false;
  const double t_ground = n.dot(robot_.bounds.ground_point_B - ray_.origin) / down;
  const double farthest = estimate_.segment_far_m + robot_.base->max_drive_m;
  const double far = std::min(t_ground + options_.approach.margin_m, farthest);
  if (far <= estimate_.segment_far_m) return false;
  estimate_.segment_far_m = far;
  return true;
}

// AIM and SCAN, one sweep at a time: a designation waits for another's sweep, then may reuse it.
absl::Status Run::Acquire() {
  std::lock_guard sensor(sweeps_->mutex);
  ScanWindow window;
  bool reuse = false;
  bool streaming = false;
  {
    StageTimer timer(Stage::kAim, result_);
    if (absl::Status s = ChooseSensor(&window); !s.ok()) return s;
    streaming = sensor_->kind == geometry::SensorKind::kContinuous3d;
    if (streaming) {
      Emit(Stage::kAim, absl::StrCat("skipped: ", sensor_->id, " streams continuously and ",
                                     window.message.empty() ? "sees the segment" : window.message));
      if (absl::Status s = Cancelled(Stage::kAim); !s.ok()) return s;
    } else {
      absl::StatusOr<bool> can_reuse = CanReuse(window);
      if (!can_reuse.ok()) return can_reuse.status();
      reuse = *can_reuse;
      if (!reuse) {
        if (absl::Status s = Aim(window, &timer); !s.ok()) return s;
      }
    }
  }
  result_->swept = !reuse && !streaming;
  if (streaming) return AwaitStream();
  return reuse ? absl::OkStatus() : Scan(window);
}

namespace {

// Device work a plan needs, least first: a streaming sensor that sees the segment, a frame
// sensor that does, one to point, a sweep (which points too, then tilts through the window).
int Cost(const RangeSensorInfo& sensor, const ScanWindow& window) {
  if (sensor.kind == geometry::SensorKind::kContinuous3d) return 0;  // its data comes anyway.
  if (sensor.kind == geometry::SensorKind::kSwept2d) return 3;
  return window.aim ? 2 : 1;
}

}  // namespace

// Plans every sensor and keeps the cheapest that can cover the segment; when none can, the
// first one's refusal (FAILED_PRECONDITION "outside depth_camera's view") names every sensor.
absl::Status Run::ChooseSensor(ScanWindow* window) {
  const std::vector<RangeSensorInfo> sensors =
      robot_.sensors.empty() ? std::vector<RangeSensorInfo>{RangeSensorInfo{}} : robot_.sensors;
  absl::Status refused;
  std::string reasons;
  int best = -1;
  for (size_t k = 0; k < sensors.size(); ++k) {
    PoiEstimate estimate_M = estimate_;
    estimate_M.p_BoPoi_B = X_MB_ * estimate_.p_BoPoi_B;
    absl::StatusOr<ScanWindow> planned = ports_.perception->PlanScan(
        InMap(ray_), estimate_M, now_, sensors[k], robot_.ptu_joint_names);
    if (!planned.ok()) {
      if (refused.ok()) refused = planned.status();
      absl::StrAppend(&reasons, reasons.empty() ? "" : "; ", planned.status().message());
      continue;
    }
    if (best < 0 || Cost(sensors[k], *planned) < Cost(*sensor_, *window)) {
      best = static_cast<int>(k);
      *window = *std::move(planned);
      sensor_ = sensors[k];
    }
  }
  if (best < 0) {
    return AtStage(Stage::kAim,
                   sensors.size() == 1 ? refused : absl::Status(refused.code(), reasons));
  }
  result_->sensor = sensor_;
  return absl::OkStatus();
}

// The map need not be refreshed when this sensor's last data covered this ray's window, is fresh,
// and the map (which a restart or ClearMap may have emptied since) has a hit along the ray. A hit
// from a sweep aimed elsewhere is not enough: it may be a grazed edge in front of the object. A
// frame sensor's data must also be newer than the clicked frame (the object may have moved).
absl::StatusOr<bool> Run::CanReuse(const ScanWindow& window) {
  if (options_.reuse_age_s <= 0 || !sweeps_->valid || sweeps_->sensor_id != sensor_->id)
    return false;
  const double age_s = (now_.stamp_ns - sweeps_->stamp_ns) * 1e-9;
  constexpr double kAngleTolerance = 1e-3;  // radians.
  const bool frame_sensor = sensor_->kind != geometry::SensorKind::kSwept2d;
  const double half = frame_sensor ? 0.0 : window.tilt_range / 2;
  const bool covered = std::abs(window.pan - sweeps_->pan) <= kAngleTolerance &&
                       window.tilt_center - half >= sweeps_->tilt_min - kAngleTolerance &&
                       window.tilt_center + half <= sweeps_->tilt_max + kAngleTolerance;
  // A click on "the latest frame" (no stamp) may be newer than any frame in the map.
  const bool after_click = !frame_sensor || (request_.frame_stamp_ns != 0 &&
                                             sweeps_->stamp_ns >= request_.frame_stamp_ns);
  if (age_s > options_.reuse_age_s || !covered || !after_click) return false;
  absl::StatusOr<CastOutcome> cast = ports_.perception->CastRay(InMap(ray_), CastMode::kPaper);
  if (!cast.ok()) return AtStage(Stage::kScan, cast.status());
  if (!cast->hit) return false;  // nothing along the ray, or an empty map: sweep.
  Emit(Stage::kScan,
       absl::StrCat("skipped the ", frame_sensor ? "frame" : "sweep", ": the last one of ",
                    sensor_->id, ", ", age_s, " s ago, covered this ray"));
  return true;
}

absl::Status Run::Aim(const ScanWindow& window, StageTimer* timer) {
  const std::string& name = sensor_->id.empty() ? std::string("the 3D sensor") : sensor_->id;
  if (!window.aim) {
    Emit(Stage::kAim, absl::StrCat("skipped: ", window.message));
    return Cancelled(Stage::kAim);
  }
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<int64_t> device_ns = ports_.devices->Aim(window.pan, window.tilt_center);
  if (!device_ns.ok()) return AtStage(Stage::kAim, device_ns.status());
  timer->AddDevice(*device_ns, StageTimer::Since(t0));
  if (sensor_->kind == geometry::SensorKind::kSwept2d) {
    Emit(Stage::kAim,
         absl::StrCat("aimed ", name, ": pan ", window.pan, " rad, tilt ", window.tilt_center,
                      " rad; sweeping ", window.tilt_range, " rad"));
  } else {
    Emit(Stage::kAim, absl::StrCat("pointed ", name, " at the estimate: pan ", window.pan,
                                   " rad, tilt ", window.tilt_center, " rad"));
  }
  return Cancelled(Stage::kAim);
}

// A continuous_3d sensor feeds perception's rolling map by itself: SCAN only waits until the map
// holds a frame taken after the clicked one (the object may have moved since).
absl::Status Run::AwaitStream() {
  StageTimer timer(Stage::kScan, result_);
  const int64_t click_ns = ClickStamp();
  const auto t0 = StageTimer::Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<StageTimer::Clock::duration>(
                                 std::chrono::duration<double>(options_.stream_wait_s));
  for (;;) {
    absl::StatusOr<int64_t> newest = ports_.perception->NewestScanStamp();
    if (!newest.ok()) return AtStage(Stage::kScan, newest.status());
    if (*newest >= click_ns) {
      timer.AddDevice(0, StageTimer::Since(t0));
      Emit(Stage::kScan, absl::StrCat("used ", sensor_->id, "'s stream: the map holds a frame ",
                                      (*newest - click_ns) * 1e-9, " s newer than the click"));
      return Cancelled(Stage::kScan);
    }
    if (absl::Status s = Cancelled(Stage::kScan); !s.ok()) return s;
    if (StageTimer::Clock::now() > deadline) {
      return AtStage(Stage::kScan,
                     absl::DeadlineExceededError(absl::StrCat(
                         "no frame of ", sensor_->id, " newer than the click reached the map in ",
                         options_.stream_wait_s, " s (is perception receiving its stream?)")));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

absl::Status Run::Scan(const ScanWindow& window) {
  StageTimer timer(Stage::kScan, result_);
  const bool frame_sensor = sensor_->kind != geometry::SensorKind::kSwept2d;
  ScanWindow swept = window;
  // A frame sensor's window is a point (where the PTU is to be); a swept one's at least a few
  // lines.
  constexpr double kFrameWindowRad = 1e-3;
  // (A window cut at a tilt limit is swept as planned: widening it would leave the limits.)
  swept.tilt_range = frame_sensor     ? kFrameWindowRad
                     : window.clamped ? window.tilt_range
                                      : std::max(window.tilt_range, options_.min_sweep_range_rad);
  // A frame sensor's frame starts at the click or later (a recording: the clicked frame's cloud).
  swept.not_before_ns = frame_sensor ? std::max(request_.frame_stamp_ns, data_after_ns_) : 0;
  absl::StatusOr<std::unique_ptr<MapWriter>> map = ports_.perception->BeginInsert();
  if (!map.ok()) return AtStage(Stage::kScan, map.status());
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<int64_t> device_ns = ports_.devices->Scan(sensor_->id, swept, **map, cancelled_);
  absl::StatusOr<InsertSummary> inserted = (*map)->Finish();
  timer.AddDevice(device_ns.ok() ? *device_ns : 0, StageTimer::Since(t0));
  if (absl::Status s = Cancelled(Stage::kScan); !s.ok()) return s;
  if (!device_ns.ok()) return AtStage(Stage::kScan, device_ns.status());
  if (!inserted.ok()) return AtStage(Stage::kScan, inserted.status());
  sweeps_->valid = true;
  sweeps_->sensor_id = sensor_->id;
  sweeps_->pan = swept.pan;
  sweeps_->tilt_min = frame_sensor ? swept.tilt_center : swept.tilt_center - swept.tilt_range / 2;
  sweeps_->tilt_max = frame_sensor ? swept.tilt_center : swept.tilt_center + swept.tilt_range / 2;
  sweeps_->stamp_ns = now_.stamp_ns;
  Emit(Stage::kScan,
       absl::StrCat(frame_sensor ? "took one frame of " : "swept ",
                    sensor_->id.empty() ? "the 3D sensor" : sensor_->id, ": ",
                    inserted->points_received, " points, ", inserted->points_inserted,
                    " into the map, ", inserted->points_self_filtered, " on the robot itself"));
  return Cancelled(Stage::kScan);
}

absl::Status Run::Refine() {
  StageTimer timer(Stage::kRefine, result_);
  absl::StatusOr<CastOutcome> cast = ports_.perception->CastRay(InMap(ray_), CastMode::kRefined);
  if (!cast.ok()) return AtStage(Stage::kRefine, cast.status());
  if (cast->hit) cast->hit = FromMap(*cast->hit);
  if (!cast->hit) {
    // The sweep covered the ray inside the arm's reach only; when the ray leaves that reach
    // before it meets the ground, finding nothing means the object is beyond reach.
    if (estimate_.source == EstimateSource::kSphere) {
      return AtStage(Stage::kRefine,
                     absl::OutOfRangeError(absl::StrCat(
                         "nothing along the ray within the arm's reach (it leaves the workspace "
                         "sphere of radius ",
                         robot_.bounds.workspace_radius_m, " m at ", estimate_.segment_far_m,
                         " m): the object is out of reach (perception: ", cast->miss_reason, ")")));
    }
    return AtStage(Stage::kRefine,
                   absl::NotFoundError(absl::StrCat("perception: ", cast->miss_reason)));
  }
  const Hit& hit = *cast->hit;
  // A point it could not be sure of, beyond where the ray leaves the arm's reach: clicking again
  // will not help, driving closer may.
  const bool unsure = !hit.refined || hit.confidence < options_.min_confidence;
  if (unsure && estimate_.source == EstimateSource::kSphere &&
      hit.distance_m > estimate_.segment_far_m) {
    return AtStage(Stage::kRefine,
                   absl::OutOfRangeError(absl::StrCat(
                       "the first points along the ray lie ", hit.distance_m,
                       " m along it, past where it leaves the arm's workspace sphere (radius ",
                       robot_.bounds.workspace_radius_m, " m, at ", estimate_.segment_far_m,
                       " m): the object is out of reach")));
  }
  // Never a confident wrong answer: without a surface fitted along the ray, or one fitted too
  // loosely, the POI may be a point of whatever lies around or behind the clicked surface.
  // A ray that grazes what it found, or found it well past points it could fit no surface to, has
  // often passed an object whose face the sensor did not see, to the ground behind it (seen in
  // perception_accuracy: 0.2 m behind the red box, 2 m behind the bag).
  const double incidence_deg = hit.incidence_rad * 180 / M_PI;
  if (hit.refined && incidence_deg > options_.max_incidence_deg) {
    return AtStage(Stage::kRefine,
                   absl::FailedPreconditionError(absl::StrCat(
                       "the ray grazes the surface it found (", incidence_deg,
                       " deg from its normal, over ", options_.max_incidence_deg,
                       "), which may lie behind the clicked object: click again where the "
                       "object faces the camera, or rescan")));
  }
  if (hit.refined && hit.passed_m > options_.max_passed_m) {
    return AtStage(Stage::kRefine,
                   absl::FailedPreconditionError(absl::StrCat(
                       "the surface found lies ", hit.passed_m,
                       " m past the first points along the ray, which fit no surface: it may be "
                       "behind the clicked object. Click again on a clear part of it, or rescan")));
  }
  if (!hit.refined || hit.confidence < options_.min_confidence) {
    return AtStage(
        Stage::kRefine,
        absl::FailedPreconditionError(absl::StrCat(
            "cannot tell the clicked surface from what is around it (",
            hit.refined ? absl::StrCat("confidence ", hit.confidence, " < ",
                                       options_.min_confidence, ", fit residual ", hit.fit_rms_m,
                                       " m, ", hit.points_fitted, " points")
                        : "no surface fits the points along the ray",
            "): click again on a clear part of the object, or rescan")));
  }
  result_->refined = hit;
  emit_(Event{.stage = Stage::kRefine,
              .message = absl::StrCat(
                  "refined POI ", hit.distance_m, " m along the ray, confidence ", hit.confidence,
                  " (fit residual ", 1e3 * hit.fit_rms_m, " mm over ", hit.points_fitted,
                  " points, ", hit.incidence_rad * 180 / M_PI, " deg from the normal)"),
              .point = hit.p_BoPoi_B});
  return Cancelled(Stage::kRefine);
}

absl::Status Run::Goal(double standoff_m) {
  StageTimer timer(Stage::kGoal, result_);
  absl::StatusOr<Eigen::Isometry3d> X_BG =
      ports_.kinematics->ComputeGoalPose(result_->refined->p_BoPoi_B, standoff_m);
  if (!X_BG.ok()) return AtStage(Stage::kGoal, X_BG.status());
  result_->X_BG = *X_BG;
  emit_(Event{.stage = Stage::kGoal,
              .message = absl::StrCat("goal pose ", standoff_m, " m off the POI"),
              .pose = *X_BG});
  return Cancelled(Stage::kGoal);
}

absl::Status Run::Ik() {
  StageTimer timer(Stage::kIk, result_);
  absl::StatusOr<JointState> now = JointsNow(Stage::kIk);
  if (!now.ok()) return now.status();
  current_ = ArmJoints(*now, robot_.arm_joint_names);
  absl::StatusOr<IkSolutions> solved = ports_.kinematics->SolveIk(*result_->X_BG, current_);
  if (!solved.ok()) return AtStage(Stage::kIk, solved.status());
  if (solved->solutions.empty())
    return AtStage(Stage::kIk, absl::OutOfRangeError("kinematics: no solution"));
  solutions_ = solved->solutions;
  result_->joint_solution = solutions_[0];
  result_->ik_mode = solved->mode;
  const double nearest = solved->distances.empty() ? 0.0 : solved->distances[0];
  Emit(Stage::kIk, absl::StrCat(solutions_.size(), " solutions (", solved->mode, "), the nearest ",
                                nearest, " from the current joints"));
  return Cancelled(Stage::kIk);
}

// The nearest solution first; when its goal is in collision, or no path to it is found in time,
// the next ones (a different elbow or wrist may be free), up to max_solutions_tried.
absl::Status Run::Plan(double standoff_m) {
  StageTimer timer(Stage::kPlan, result_);
  // Only what the arm can touch: a map grows with every scan and every drive.
  const MapRegion reach{.p_MoC_M = X_MB_ * robot_.bounds.workspace_center_B,
                        .radius_m = robot_.bounds.collision_radius_m};
  absl::StatusOr<VoxelSet> voxels = ports_.perception->GetOccupiedVoxels(reach);
  if (!voxels.ok()) return AtStage(Stage::kPlan, voxels.status());
  if (MapFrame() != robot_.base_frame) {  // into B, where the planner works.
    const Eigen::Isometry3d X_BM = X_MB_.inverse();
    for (Eigen::Vector3d& center : voxels->centers) center = X_BM * center;
    voxels->frame_id = robot_.base_frame;
  }
  std::string failures;
  const size_t tries =
      std::min(solutions_.size(), static_cast<size_t>(options_.max_solutions_tried));
  for (size_t k = 0; k < tries; ++k) {
    absl::StatusOr<bool> planned = PlanTo(k, standoff_m, *voxels, &failures);
    if (!planned.ok()) return planned.status();
    if (*planned) return Cancelled(Stage::kPlan);
    if (absl::Status s = Cancelled(Stage::kPlan); !s.ok()) return s;
  }
  return AtStage(Stage::kPlan, absl::AbortedError(absl::StrCat(
                                   "kinematics: no collision-free path (", failures, ")")));
}

// True when solution k has a path (now the result's); false to try the next one.
absl::StatusOr<bool> Run::PlanTo(size_t k, double standoff_m, const VoxelSet& voxels,
                                 std::string* failures) {
  const PathRequest path_request{
      .start = current_,
      .goal = solutions_[k],
      .voxels = &voxels,
      .allowed_zone_center_B = result_->refined->p_BoPoi_B,
      .allowed_zone_radius_m = standoff_m + options_.allowed_zone_extra_m,
      .max_planning_time_s = options_.plan_time_s,
      .stop_at_corners = options_.stop_at_corners};
  absl::StatusOr<PathPlan> plan = ports_.kinematics->PlanPath(path_request);
  if (!plan.ok()) return AtStage(Stage::kPlan, plan.status());
  if (plan->outcome == PlanOutcome::kExact) {
    result_->joint_solution = solutions_[k];
    result_->path = std::move(plan->trajectory);
    Emit(Stage::kPlan, absl::StrCat("collision-checked path of ", result_->path.points.size(),
                                    " points to IK solution ", k + 1, " of ", solutions_.size(),
                                    ", against ", voxels.centers.size(), " map voxels"));
    return true;
  }
  absl::StrAppend(failures, failures->empty() ? "" : "; ", "solution ", k + 1, ": ",
                  PlanOutcomeName(plan->outcome), " ", plan->message);
  if (plan->outcome == PlanOutcome::kInvalidStart) {  // no other goal helps then.
    return AtStage(Stage::kPlan, absl::FailedPreconditionError(absl::StrCat(
                                     "kinematics: the arm's start is invalid (", *failures, ")")));
  }
  Emit(Stage::kPlan,
       absl::StrCat("no path to IK solution ", k + 1, " (", PlanOutcomeName(plan->outcome), ")"));
  return false;
}

absl::StatusOr<Eigen::Isometry3d> Run::Lookup(Stage stage, const std::string& to,
                                              const std::string& from, int64_t stamp_ns) const {
  absl::StatusOr<Eigen::Isometry3d> X = LookupPose(robot_, to, from, stamp_ns);
  if (!X.ok()) return AtStage(stage, X.status());
  return X;
}

absl::Status Run::UpdateMapPose(Stage stage) {
  if (MapFrame() == robot_.base_frame) return absl::OkStatus();
  absl::StatusOr<Eigen::Isometry3d> X_MB =
      Lookup(stage, MapFrame(), robot_.base_frame, now_.stamp_ns);
  if (!X_MB.ok()) return X_MB.status();
  X_MB_ = *X_MB;
  return absl::OkStatus();
}

orchestration::Ray Run::InMap(const orchestration::Ray& ray_B) const {
  if (MapFrame() == robot_.base_frame) return ray_B;
  return {.frame_id = MapFrame(),
          .origin = X_MB_ * ray_B.origin,
          .direction = X_MB_.linear() * ray_B.direction};
}

Hit Run::FromMap(Hit hit_M) const {
  if (MapFrame() == robot_.base_frame) return hit_M;
  hit_M.p_BoPoi_B = X_MB_.inverse() * hit_M.p_BoPoi_B;
  hit_M.frame_id = robot_.base_frame;
  return hit_M;
}

absl::StatusOr<geometry::Pose2d> Run::BasePose(const JointState& joints) const {
  double q[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const std::string& name = robot_.base->joint_names[k];
    const auto it = std::find(joints.names.begin(), joints.names.end(), name);
    if (it == joints.names.end() ||
        static_cast<size_t>(it - joints.names.begin()) >= joints.positions.size()) {
      return AtStage(Stage::kApproach,
                     absl::FailedPreconditionError(absl::StrCat(
                         "the joint state has no base joint '", name, "': where is the base?")));
    }
    q[k] = joints.positions[it - joints.names.begin()];
  }
  return geometry::Pose2d{q[0], q[1], q[2]};
}

// The base poses ApproachCandidates proposes, nearest by drive time first: the first whose
// drive the map shows free and from which the arm has an IK solution is the approach. When none
// is, the search runs again on the map with unseen ground taken as free; if that finds a route,
// the 3D sensor looks at the route's unseen ground and the search runs again on what it saw, up
// to options.max_looks times. (Plan optimistically, then look: a way round behind an object is
// found once a sensor has seen it.)
absl::Status Run::Approach(double standoff_m, const absl::Status& from_here) {
  StageTimer timer(Stage::kApproach, result_);
  const MobileBaseInfo& base = *robot_.base;
  absl::StatusOr<geometry::Pose2d> now = BasePose(now_);
  absl::StatusOr<Eigen::Isometry3d> X_OB =
      Lookup(Stage::kApproach, base.odom_frame, robot_.base_frame, now_.stamp_ns);
  absl::StatusOr<Eigen::Isometry3d> X_BaseB =
      Lookup(Stage::kApproach, base.base_link, robot_.base_frame, now_.stamp_ns);
  for (const absl::Status& s : {now.status(), X_OB.status(), X_BaseB.status()}) {
    if (!s.ok()) return s;
  }
  const Eigen::Vector3d p_OPoi = *X_OB * result_->refined->p_BoPoi_B;
  const ReachModel reach{.p_BaseC_Base = *X_BaseB * robot_.bounds.workspace_center_B,
                         .radius_m = robot_.bounds.workspace_radius_m,
                         .X_BaseB = *X_BaseB};
  const std::vector<ApproachCandidate> candidates =
      ApproachCandidates(*now, p_OPoi, reach, base.limits, base.max_drive_m, options_.approach);
  const std::string here = absl::StrCat(from_here.message(), "; APPROACH: ");
  if (candidates.empty()) {
    return absl::OutOfRangeError(absl::StrCat(
        here, "no base pose within ", base.max_drive_m,
        " m brings the POI into the arm's workspace sphere (it is too high or too low)"));
  }
  Search search;
  std::vector<int8_t> reachable(candidates.size(), -1);
  std::vector<Eigen::Vector3d> looked_at_O;  // unseen ground the sensor was aimed at.
  int blind_said = 0;                        // blind cells the events have told of.
  for (int look = 0;; ++look) {
    absl::StatusOr<GroundMap> ground = GroundNow(*now);
    if (!ground.ok()) return ground.status();
    if (const int blind = ground->AcceptBlind(looked_at_O, *now, Footprint()); blind > blind_said) {
      blind_said = blind;
      Emit(Stage::kApproach,
           absl::StrFormat("%d cells of %.2f m of ground beside the robot count as seen: %s cannot "
                           "see them from here (approach.blind_zone_m %.2f m)",
                           blind, options_.approach.cell_m, sensor_ ? sensor_->id : "the sensor",
                           options_.approach.blind_zone_m));
    }
    absl::StatusOr<Search> found =
        SearchApproach(*ground, *now, candidates, *X_BaseB, standoff_m, &reachable);
    if (!found.ok()) return found.status();
    search = *std::move(found);
    if (search.chosen || !search.refusal || look >= options_.approach.max_looks) break;
    // Where would a look open a way? The best route if the unseen ground were only ground.
    absl::StatusOr<Search> hoped = SearchApproach(ground->Optimistic(looked_at_O), *now, candidates,
                                                  *X_BaseB, standoff_m, &reachable);
    if (!hoped.ok()) return hoped.status();
    if (!hoped->chosen) break;  // obstacles alone block every way: no look can help.
    const std::vector<Eigen::Vector3d> unseen = ground->Unseen(*now, *hoped->chosen, Footprint());
    if (unseen.empty()) break;
    if (absl::Status looked = LookAtUnseen(unseen, *X_OB, &timer); !looked.ok()) return looked;
    looked_at_O.insert(looked_at_O.end(), unseen.begin(), unseen.end());
    // A look takes seconds of device time, and the joint history keeps a bounded window: the
    // next lookups use the joints now (the base and the arm have not moved; the PTU has).
    absl::StatusOr<JointState> joints = JointsNow(Stage::kApproach);
    if (!joints.ok()) return joints.status();
    now_ = *std::move(joints);
  }
  if (search.chosen) return DriveOrSuggest(*now, *search.chosen, here, &timer);
  if (search.refusal) {
    return absl::FailedPreconditionError(absl::StrCat(
        here, "no free approach: the nearest drive to a pose the arm could work from crosses ",
        search.refusal->Describe(base.odom_frame),
        search.refusal->kind == GroundMap::Verdict::Kind::kUnknown
            ? " (the sensors cannot see it from here: drive by hand, or designate again from "
              "another camera)"
            : ""));
  }
  return absl::OutOfRangeError(absl::StrCat(here, "the arm has no IK solution from any of ",
                                            search.ik_checks, " base poses tried"));
}

// Candidates in drive-time order, each whose IK the arm has: the straight drive when the map
// shows it free, else a route round through one via point. The fastest route found wins; the
// search stops once no later candidate could beat it. The first candidate the map refused (with
// no route round) is kept for the refusal.
absl::StatusOr<Run::Search> Run::SearchApproach(const GroundMap& ground,
                                                const geometry::Pose2d& now,
                                                const std::vector<ApproachCandidate>& candidates,
                                                const Eigen::Isometry3d& X_BaseB, double standoff_m,
                                                std::vector<int8_t>* reachable) {
  constexpr int kMaxRoutedCandidates = 4;  // via searches cost a few hundred drive checks each.
  Search search;
  int routed = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const ApproachCandidate& candidate = candidates[c];
    if (search.ik_checks >= options_.approach.max_ik_checks) break;
    if (search.chosen && candidate.drive_time_s >= search.chosen->drive_time_s) break;
    const GroundMap::Verdict verdict = ground.CheckDrive(now, candidate.pose, Footprint());
    const bool free = verdict.kind == GroundMap::Verdict::Kind::kFree;
    // A route round is sought only to a pose that is free itself, for a few candidates.
    const bool may_route = !free && routed < kMaxRoutedCandidates &&
                           ground.CheckDrive(candidate.pose, candidate.pose, Footprint()).kind ==
                               GroundMap::Verdict::Kind::kFree;
    if (!free && !may_route && search.refusal) continue;
    ++search.ik_checks;
    if ((*reachable)[c] < 0) {
      absl::StatusOr<bool> answer = ReachableFrom(candidate.pose, X_BaseB, standoff_m);
      if (!answer.ok()) return answer.status();
      (*reachable)[c] = *answer;
    }
    if ((*reachable)[c] == 0) continue;
    std::optional<ApproachRoute> route;
    if (free) {
      route = ApproachRoute{{}, candidate.pose, candidate.drive_time_s, candidate.distance_m};
    } else if (may_route) {
      ++routed;
      route = ground.FreeRoute(now, candidate.pose, Footprint(), robot_.base->limits);
    }
    if (!route && !search.refusal) {
      search.refusal = verdict;
      search.refused = candidate;
    }
    if (route && (!search.chosen || route->drive_time_s < search.chosen->drive_time_s))
      search.chosen = route;
  }
  return search;
}

// One look of the 3D sensor at the unseen ground along a drive, into the map.
absl::Status Run::LookAtUnseen(const std::vector<Eigen::Vector3d>& unseen_O,
                               const Eigen::Isometry3d& X_OB, StageTimer* timer) {
  if (unseen_O.empty() || !sensor_) return absl::OkStatus();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : unseen_O) centre += p;
  centre /= static_cast<double>(unseen_O.size());
  double extent = options_.approach.cell_m;
  for (const Eigen::Vector3d& p : unseen_O) extent = std::max(extent, 2 * (p - centre).norm());
  ScanWindow window{.look_at_B = X_OB.inverse() * centre, .extent_m = extent};
  absl::StatusOr<std::unique_ptr<MapWriter>> map = ports_.perception->BeginInsert();
  if (!map.ok()) return AtStage(Stage::kApproach, map.status());
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<int64_t> device_ns = ports_.devices->Scan(sensor_->id, window, **map, cancelled_);
  absl::StatusOr<InsertSummary> inserted = (*map)->Finish();
  timer->AddDevice(device_ns.ok() ? *device_ns : 0, StageTimer::Since(t0));
  if (absl::Status s = Cancelled(Stage::kApproach); !s.ok()) return s;
  if (!device_ns.ok()) return AtStage(Stage::kApproach, device_ns.status());
  if (!inserted.ok()) return AtStage(Stage::kApproach, inserted.status());
  {
    std::lock_guard sensor(sweeps_->mutex);
    sweeps_->valid = false;  // the sensor now points elsewhere.
  }
  Emit(Stage::kApproach,
       absl::StrCat("looked at the unseen ground along the way with ", sensor_->id, ": ",
                    inserted->points_inserted, " points into the map"));
  return absl::OkStatus();
}

absl::Status Run::DriveOrSuggest(const geometry::Pose2d& now, const ApproachRoute& route,
                                 const std::string& here, StageTimer* timer) {
  ApproachPlan plan{.goal = route.goal,
                    .via = route.via,
                    .displacement = geometry::DisplacementInBase(now, route.goal),
                    .distance_m = route.distance_m,
                    .drive_time_s = route.drive_time_s};
  if (absl::Status s = DrawingOf(now, &plan); !s.ok()) return s;
  result_->approach = plan;
  const std::string drive = absl::StrFormat(
      "drive %.2f m forward, %.2f m left, turn %.0f deg (%.2f m, %.1f s%s)", plan.displacement.x(),
      plan.displacement.y(), plan.displacement.z() * 180 / M_PI, plan.distance_m, plan.drive_time_s,
      plan.via.empty() ? ""
      : plan.via.size() == 1
          ? absl::StrFormat(", round through (%.2f, %.2f)", plan.via[0].x, plan.via[0].y)
          : absl::StrFormat(", round through %d points, the first (%.2f, %.2f)", plan.via.size(),
                            plan.via[0].x, plan.via[0].y));
  emit_(Event{.stage = Stage::kApproach,
              .message = absl::StrCat("the arm reaches the POI after an approach: ", drive),
              .approach = plan,
              .result = result_});
  if (!request_.execute || !request_.allow_base_motion) {
    return absl::OutOfRangeError(
        absl::StrCat(here, "out of the arm's reach from here; suggested: ", drive,
                     request_.execute ? " (designate with allow_base_motion to drive there)"
                                      : " (plan-only: nothing moved)"));
  }
  if (absl::Status s = Drive(plan, timer); !s.ok()) return s;
  result_->approach->driven = true;
  return Cancelled(Stage::kApproach);
}

// Where the robot would stand and the way there, on the ground in B now, for a client to draw
// through the clicked camera.
absl::Status Run::DrawingOf(const geometry::Pose2d& now, ApproachPlan* plan) const {
  absl::StatusOr<Eigen::Isometry3d> X_OB =
      Lookup(Stage::kApproach, robot_.base->odom_frame, robot_.base_frame, now_.stamp_ns);
  if (!X_OB.ok()) return X_OB.status();
  const Eigen::Isometry3d X_BO = X_OB->inverse();
  const Eigen::Vector3d ground_point_O = *X_OB * robot_.bounds.ground_point_B;
  const Eigen::Vector3d ground_normal_O = X_OB->linear() * robot_.bounds.ground_normal_B;
  for (const Eigen::Vector3d& corner_O :
       FootprintOnGround(plan->goal, Footprint(), ground_point_O, ground_normal_O)) {
    plan->outline_B.push_back(X_BO * corner_O);
  }
  std::vector<geometry::Pose2d> stops = {now};
  stops.insert(stops.end(), plan->via.begin(), plan->via.end());
  stops.push_back(plan->goal);
  for (const geometry::Pose2d& stop : stops) {
    plan->route_B.push_back(X_BO *
                            OnGroundPlane({stop.x, stop.y}, ground_point_O, ground_normal_O));
  }
  return absl::OkStatus();
}

absl::StatusOr<bool> Run::ReachableFrom(const geometry::Pose2d& pose,
                                        const Eigen::Isometry3d& X_BaseB, double standoff_m) {
  const Eigen::Isometry3d X_OB_there = ArmBaseInOdom(pose, X_BaseB);
  absl::StatusOr<Eigen::Isometry3d> X_OB =
      Lookup(Stage::kApproach, robot_.base->odom_frame, robot_.base_frame, now_.stamp_ns);
  if (!X_OB.ok()) return X_OB.status();
  const Eigen::Vector3d p_BtPoi = X_OB_there.inverse() * (*X_OB * result_->refined->p_BoPoi_B);
  absl::StatusOr<bool> reachable = HasIkSolution(*ports_.kinematics, p_BtPoi, standoff_m, current_);
  if (!reachable.ok()) return AtStage(Stage::kApproach, reachable.status());
  return reachable;
}

// What the map says of the ground now, in the odometry frame, with the robot standing at
// `standing`.
absl::StatusOr<GroundMap> Run::GroundNow(const geometry::Pose2d& standing) {
  const std::string& odom = robot_.base->odom_frame;
  absl::StatusOr<VoxelSet> voxels = ports_.perception->GetOccupiedVoxels(MapRegion{});
  if (!voxels.ok()) return AtStage(Stage::kApproach, voxels.status());
  absl::StatusOr<Eigen::Isometry3d> X_OM =
      Lookup(Stage::kApproach, odom, MapFrame(), now_.stamp_ns);
  absl::StatusOr<Eigen::Isometry3d> X_OB =
      Lookup(Stage::kApproach, odom, robot_.base_frame, now_.stamp_ns);
  if (!X_OM.ok()) return X_OM.status();
  if (!X_OB.ok()) return X_OB.status();
  for (Eigen::Vector3d& center : voxels->centers) center = *X_OM * center;
  GroundMap ground(voxels->centers, *X_OB * robot_.bounds.ground_point_B,
                   X_OB->linear() * robot_.bounds.ground_normal_B, options_.approach);
  ground.MarkStanding(standing, Footprint());
  return ground;
}

// Drives there leg by leg, watching the map: when newer data reaches it (a streaming sensor), the
// rest of the way is checked again and the base stops short of an obstacle.
absl::Status Run::Drive(const ApproachPlan& plan, StageTimer* timer) {
  absl::StatusOr<int64_t> seen_stamp = ports_.perception->NewestScanStamp();
  if (!seen_stamp.ok()) return AtStage(Stage::kApproach, seen_stamp.status());
  std::vector<geometry::Pose2d> legs = plan.via;
  legs.push_back(plan.goal);
  std::optional<GroundMap::Verdict> blocked;
  for (size_t leg = 0; leg < legs.size(); ++leg) {
    int reported = -1;
    const auto progress = [&](double fraction) {
      const int tenth = static_cast<int>(10 * fraction);
      if (tenth > reported) {
        reported = tenth;
        Emit(Stage::kApproach,
             absl::StrCat("driving",
                          legs.size() > 1 ? absl::StrCat(" leg ", leg + 1, " of ", legs.size())
                                          : std::string(),
                          ": ", 10 * tenth, "%"));
      }
      absl::StatusOr<int64_t> newest = ports_.perception->NewestScanStamp();
      if (!newest.ok() || *newest <= *seen_stamp) return true;
      *seen_stamp = *newest;
      blocked = BlockedAhead(legs, leg);
      return !blocked;
    };
    const auto t0 = StageTimer::Clock::now();
    absl::StatusOr<int64_t> device_ns = ports_.devices->DriveBase(legs[leg], progress, cancelled_);
    timer->AddDevice(device_ns.ok() ? *device_ns : 0, StageTimer::Since(t0));
    if (cancelled_()) {
      return AtStage(Stage::kApproach,
                     absl::CancelledError("the designation was cancelled; the base stopped"));
    }
    if (blocked) {
      return AtStage(Stage::kApproach,
                     absl::FailedPreconditionError(
                         absl::StrCat("the base stopped: the map now shows ",
                                      blocked->Describe(robot_.base->odom_frame), " in the way")));
    }
    if (!device_ns.ok()) return AtStage(Stage::kApproach, device_ns.status());
  }
  return absl::OkStatus();
}

// An obstacle the map now shows on the rest of the way (from where the base is, through the
// remaining legs), or none.
std::optional<GroundMap::Verdict> Run::BlockedAhead(const std::vector<geometry::Pose2d>& legs,
                                                    size_t leg) {
  absl::StatusOr<JointState> joints = JointsNow(Stage::kApproach);
  if (!joints.ok()) return std::nullopt;
  now_ = *std::move(joints);
  absl::StatusOr<geometry::Pose2d> here = BasePose(now_);
  if (!here.ok()) return std::nullopt;
  absl::StatusOr<GroundMap> ground = GroundNow(*here);
  if (!ground.ok()) return std::nullopt;
  geometry::Pose2d from = *here;
  for (size_t k = leg; k < legs.size(); ++k) {
    const GroundMap::Verdict verdict = ground->CheckDrive(from, legs[k], Footprint());
    if (verdict.kind == GroundMap::Verdict::Kind::kBlocked) return verdict;
    from = legs[k];
  }
  return std::nullopt;
}

// After the drive: a ray from the clicked camera's new pose through the POI found before, then
// ESTIMATE to PLAN again, so the sensor looks at the object from here and the POI is refined
// from what it sees now.
absl::Status Run::AgainFromHere(double standoff_m) {
  absl::StatusOr<JointState> now = JointsNow(Stage::kApproach);
  if (!now.ok()) return now.status();
  const Eigen::Vector3d p_MPoi = X_MB_ * result_->refined->p_BoPoi_B;
  now_ = *std::move(now);
  data_after_ns_ = now_.stamp_ns;
  {
    std::lock_guard sensor(sweeps_->mutex);
    sweeps_->valid = false;  // what it covered was seen from elsewhere.
  }
  const Eigen::Isometry3d X_MB_before = X_MB_;
  if (absl::Status s = UpdateMapPose(Stage::kRay); !s.ok()) return s;
  // The clicked camera, as it was at the click, in the arm base frame where it stands now: the
  // result's POIs are in that frame, and a client projects them through this pose.
  const Eigen::Isometry3d X_BnowBbefore = X_MB_.inverse() * X_MB_before;
  result_->X_BC = X_BnowBbefore * result_->X_BC;
  if (result_->approach) {  // its drawing too, so every point of the result shares that frame.
    for (Eigen::Vector3d& p_B : result_->approach->outline_B) p_B = X_BnowBbefore * p_B;
    for (Eigen::Vector3d& p_B : result_->approach->route_B) p_B = X_BnowBbefore * p_B;
  }
  const Eigen::Vector3d p_BPoi = X_MB_.inverse() * p_MPoi;
  absl::StatusOr<Eigen::Isometry3d> X_BC =
      Lookup(Stage::kRay, robot_.base_frame, result_->camera->frame_id, now_.stamp_ns);
  if (!X_BC.ok()) return X_BC.status();
  const Eigen::Vector3d towards = p_BPoi - X_BC->translation();
  if (towards.norm() < 1e-6) {
    return AtStage(Stage::kRay, absl::InternalError("the camera is at the POI after the drive"));
  }
  ray_ = {.frame_id = robot_.base_frame,
          .origin = X_BC->translation(),
          .direction = towards.normalized()};
  emit_(Event{.stage = Stage::kRay,
              .message = "after the approach: a ray from the camera's new pose through the POI",
              .ray = ray_});
  for (absl::Status (Run::*stage)() : {&Run::Estimate, &Run::Acquire, &Run::Refine}) {
    if (absl::Status s = (this->*stage)(); !s.ok()) return s;
  }
  if (absl::Status s = Goal(standoff_m); !s.ok()) return s;
  return Reach(standoff_m);
}

absl::Status Run::Move() {
  StageTimer timer(Stage::kMove, result_);
  if (result_->path.points.size() <= 1) {  // the planner found the arm at the goal already.
    Emit(Stage::kMove, "the arm is already at the goal: nothing to move");
    result_->executed = true;
    return absl::OkStatus();
  }
  int reported = -1;
  const auto progress = [&](double fraction) {
    const int tenth = static_cast<int>(10 * fraction);
    if (tenth <= reported) return;
    reported = tenth;
    Emit(Stage::kMove, absl::StrCat("moving: ", 10 * tenth, "%"));
  };
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<bool> done = ports_.devices->Execute(result_->path, progress, cancelled_);
  timer.AddDevice(static_cast<int64_t>(result_->path.duration_s() * 1e9), StageTimer::Since(t0));
  if (cancelled_())
    return AtStage(Stage::kMove,
                   absl::CancelledError("the designation was cancelled; the arm stopped"));
  if (!done.ok()) return AtStage(Stage::kMove, done.status());
  result_->executed = *done;
  return absl::OkStatus();
}

}  // namespace

JointState ArmJoints(const JointState& all, const std::vector<std::string>& arm_joint_names) {
  JointState arm{.stamp_ns = all.stamp_ns};
  for (const std::string& name : arm_joint_names) {
    const auto it = std::find(all.names.begin(), all.names.end(), name);
    const size_t index = it - all.names.begin();
    if (it == all.names.end() || index >= all.positions.size()) continue;  // kinematics names it.
    arm.names.push_back(name);
    arm.positions.push_back(all.positions[index]);
  }
  return arm;
}

absl::StatusOr<bool> HasIkSolution(Kinematics& kinematics, const Eigen::Vector3d& p_BoPoi_B,
                                   double standoff_m, const JointState& current) {
  absl::StatusOr<Eigen::Isometry3d> X_BG = kinematics.ComputeGoalPose(p_BoPoi_B, standoff_m);
  if (!X_BG.ok()) {
    if (X_BG.status().code() == absl::StatusCode::kInvalidArgument) return false;
    return X_BG.status();
  }
  absl::StatusOr<IkSolutions> solved = kinematics.SolveIk(*X_BG, current);
  if (!solved.ok()) {
    if (solved.status().code() == absl::StatusCode::kOutOfRange) return false;
    return solved.status();
  }
  return !solved->solutions.empty();
}

absl::StatusOr<Eigen::Isometry3d> LookupPose(const RobotContext& robot, const std::string& to,
                                             const std::string& from, int64_t stamp_ns) {
  absl::StatusOr<Eigen::Isometry3d> X = robot.history->LookupTransform(to, from, stamp_ns);
  if (!X.ok()) {
    return absl::Status(X.status().code(), absl::StrCat("pose of '", from, "' in '", to, "' at ",
                                                        stamp_ns, ": ", X.status().message()));
  }
  return X;
}

const char* StageName(Stage stage) {
  switch (stage) {
    case Stage::kRay:
      return "RAY";
    case Stage::kEstimate:
      return "ESTIMATE";
    case Stage::kAim:
      return "AIM";
    case Stage::kScan:
      return "SCAN";
    case Stage::kRefine:
      return "REFINE";
    case Stage::kGoal:
      return "GOAL";
    case Stage::kIk:
      return "IK";
    case Stage::kPlan:
      return "PLAN";
    case Stage::kMove:
      return "MOVE";
    case Stage::kDone:
      return "DONE";
    case Stage::kApproach:
      return "APPROACH";
  }
  return "STAGE_UNSPECIFIED";
}

const char* EstimateSourceName(EstimateSource source) {
  switch (source) {
    case EstimateSource::kSphere:
      return "SPHERE";
    case EstimateSource::kGround:
      return "GROUND";
    case EstimateSource::kReachFallback:
      return "REACH_FALLBACK";
  }
  return "SOURCE_UNSPECIFIED";
}

absl::Status DesignationOptions::Validate() const {
  struct Check {
    const char* name;
    double value;
    bool ok;
  };
  for (const Check& c :
       {Check{"standoff_m", standoff_m, standoff_m >= 0},
        Check{"reuse_age_s", reuse_age_s, reuse_age_s >= 0},
        Check{"plan_time_s", plan_time_s, plan_time_s > 0},
        Check{"allowed_zone_extra_m", allowed_zone_extra_m, allowed_zone_extra_m >= 0},
        Check{"max_solutions_tried", static_cast<double>(max_solutions_tried),
              max_solutions_tried >= 1},
        Check{"min_sweep_range_rad", min_sweep_range_rad, min_sweep_range_rad >= 0},
        Check{"min_confidence", min_confidence, min_confidence >= 0 && min_confidence <= 1},
        Check{"max_incidence_deg", max_incidence_deg,
              max_incidence_deg >= 0 && max_incidence_deg <= 90},
        Check{"max_passed_m", max_passed_m, max_passed_m >= 0},
        Check{"stream_wait_s", stream_wait_s, stream_wait_s > 0}}) {
    if (!std::isfinite(c.value) || !c.ok) {
      return absl::InvalidArgumentError(
          absl::StrCat("designation option ", c.name, " is out of range: ", c.value));
    }
  }
  return approach.Validate();
}

absl::Status ValidateRequest(const DesignationRequest& request, const DesignationOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (!std::isfinite(request.standoff_m) || request.standoff_m < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("standoff_m must be >= 0, got ", request.standoff_m));
  }
  if (request.frame_stamp_ns < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "frame_stamp_ns must be >= 0 (0: the latest frame), got ", request.frame_stamp_ns));
  }
  if (request.standoff_m > kMaxStandoffM) {
    return absl::InvalidArgumentError(absl::StrCat("standoff_m ", request.standoff_m,
                                                   " is over the limit of ", kMaxStandoffM, " m"));
  }
  if (!request.pixel.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat("pixel must be finite, got (", request.pixel.x(),
                                                   ", ", request.pixel.y(), ")"));
  }
  return absl::OkStatus();
}

absl::Status RunDesignation(const DesignationRequest& request, const RobotContext& robot,
                            const DesignationOptions& options, const DesignationPorts& ports,
                            SweepMemory* sweeps, const std::function<void(const Event&)>& emit,
                            const CancelFn& cancelled, DesignationResult* result) {
  if (absl::Status s = ValidateRequest(request, options); !s.ok()) return s;
  if (ports.devices == nullptr || ports.perception == nullptr || ports.kinematics == nullptr ||
      robot.history == nullptr || sweeps == nullptr) {
    return absl::InternalError(
        "RunDesignation: a port, the joint history or the sweep memory is missing");
  }
  const double standoff_m = request.standoff_m == 0 ? options.standoff_m : request.standoff_m;
  return Run(request, robot, options, ports, sweeps, emit, cancelled, result).Go(standoff_m);
}

}  // namespace designate::orchestration
