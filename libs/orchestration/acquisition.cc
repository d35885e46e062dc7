// AIM and SCAN: which 3D sensor covers the ray's segment for the least device time, whether the
// map's last data of it may be reused, pointing it, and its data into the map. APPROACH's looks at
// unseen ground take the same ScanIntoMap.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "absl/strings/str_cat.h"
#include "libs/orchestration/designation_run.h"

namespace designate::orchestration::internal {

// AIM and SCAN, one sweep at a time: a designation waits for another's sweep, then may reuse it.
absl::Status DesignationRun::Acquire() {
  SweepMemory::Turn turn(sweeps_);
  ScanPlan window;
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
      absl::StatusOr<bool> can_reuse = CanReuse(window, turn);
      if (!can_reuse.ok()) return can_reuse.status();
      reuse = *can_reuse;
      if (!reuse) {
        if (absl::Status s = Aim(window, &timer); !s.ok()) return s;
      }
    }
  }
  result_->swept = !reuse && !streaming;
  if (streaming) return AwaitStream();
  return reuse ? absl::OkStatus() : Scan(window, &turn);
}

namespace {

// Device work a plan needs, least first: a streaming sensor that sees the segment, a frame
// sensor that does, one to point, a sweep (which points too, then tilts through the window).
int Cost(const RangeSensorInfo& sensor, const ScanPlan& window) {
  if (sensor.kind == geometry::SensorKind::kContinuous3d) return 0;  // its data comes anyway.
  if (sensor.kind == geometry::SensorKind::kSwept2d) return 3;
  return window.aim ? 2 : 1;
}

}  // namespace

// Plans every sensor and keeps the cheapest that can cover the segment; when none can, the
// first one's refusal (FAILED_PRECONDITION "outside depth_camera's view") names every sensor.
absl::Status DesignationRun::ChooseSensor(ScanPlan* window) {
  const std::vector<RangeSensorInfo> sensors =
      robot_.sensors.empty() ? std::vector<RangeSensorInfo>{RangeSensorInfo{}} : robot_.sensors;
  absl::Status refused;
  std::string reasons;
  int best = -1;
  for (size_t k = 0; k < sensors.size(); ++k) {
    absl::StatusOr<ScanPlan> planned = ports_.perception->PlanScan(
        InMap(ray_B_), InMap(estimate_B_), now_, sensors[k], robot_.ptu_joint_names);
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
absl::StatusOr<bool> DesignationRun::CanReuse(const ScanPlan& window,
                                              const SweepMemory::Turn& turn) {
  const std::optional<SweepMemory::Sweep>& last = turn.last();
  if (options_.reuse_age_s <= 0 || !last || last->sensor_id != sensor_->id) return false;
  const double age_s = (now_.stamp_ns - last->stamp_ns) * 1e-9;
  constexpr double kAngleTolerance = 1e-3;  // radians.
  const bool frame_sensor = sensor_->kind != geometry::SensorKind::kSwept2d;
  const double half = frame_sensor ? 0.0 : window.tilt_range / 2;
  const bool covered = std::abs(window.pan - last->pan) <= kAngleTolerance &&
                       window.tilt_center - half >= last->tilt_min - kAngleTolerance &&
                       window.tilt_center + half <= last->tilt_max + kAngleTolerance;
  // A click on "the latest frame" (no stamp) may be newer than any frame in the map.
  const bool after_click =
      !frame_sensor || (request_.frame_stamp_ns != 0 && last->stamp_ns >= request_.frame_stamp_ns);
  if (age_s > options_.reuse_age_s || !covered || !after_click) return false;
  absl::StatusOr<CastOutcome> cast = ports_.perception->CastRay(InMap(ray_B_), CastMode::kPaper);
  if (!cast.ok()) return AtStage(Stage::kScan, cast.status());
  if (!cast->hit) return false;  // nothing along the ray, or an empty map: sweep.
  Emit(Stage::kScan,
       absl::StrCat("skipped the ", frame_sensor ? "frame" : "sweep", ": the last one of ",
                    sensor_->id, ", ", age_s, " s ago, covered this ray"));
  return true;
}

absl::Status DesignationRun::Aim(const ScanPlan& window, StageTimer* timer) {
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
                      " rad; sweeping ", window.tilt_range, " rad",
                      window.clamped ? " (the window is cut at a tilt limit: the sweep may not "
                                       "cover all of the ray's segment)"
                                     : ""));
  } else {
    Emit(Stage::kAim, absl::StrCat("pointed ", name, " at the estimate: pan ", window.pan,
                                   " rad, tilt ", window.tilt_center, " rad"));
  }
  return Cancelled(Stage::kAim);
}

// A continuous_3d sensor feeds perception's rolling map by itself: SCAN only waits until the map
// holds a frame taken after the clicked one (the object may have moved since).
absl::Status DesignationRun::AwaitStream() {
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

absl::Status DesignationRun::Scan(const ScanPlan& window, SweepMemory::Turn* turn) {
  StageTimer timer(Stage::kScan, result_);
  const bool frame_sensor = sensor_->kind != geometry::SensorKind::kSwept2d;
  ScanPlan swept = window;
  // A frame sensor's window is a point (where the PTU is to be); a swept one's at least a few
  // lines.
  constexpr double kFrameWindowRad = 1e-3;
  // (A window cut at a tilt limit is swept as planned: widening it would leave the limits.)
  swept.tilt_range = frame_sensor     ? kFrameWindowRad
                     : window.clamped ? window.tilt_range
                                      : std::max(window.tilt_range, options_.min_sweep_range_rad);
  // A frame sensor's frame starts at the click or later (a recording: the clicked frame's cloud).
  swept.not_before_ns = frame_sensor ? std::max(request_.frame_stamp_ns, data_after_ns_) : 0;
  absl::StatusOr<InsertSummary> inserted = ScanIntoMap(Stage::kScan, swept, &timer);
  if (!inserted.ok()) return inserted.status();
  const double half = frame_sensor ? 0.0 : swept.tilt_range / 2;
  turn->Remember({.sensor_id = sensor_->id,
                  .pan = swept.pan,
                  .tilt_min = swept.tilt_center - half,
                  .tilt_max = swept.tilt_center + half,
                  .stamp_ns = now_.stamp_ns});
  Emit(Stage::kScan,
       absl::StrCat(frame_sensor ? "took one frame of " : "swept ",
                    sensor_->id.empty() ? "the 3D sensor" : sensor_->id, ": ",
                    inserted->points_received, " points, ", inserted->points_inserted,
                    " into the map, ", inserted->points_self_filtered, " on the robot itself",
                    inserted->points_invalid + inserted->points_outside == 0
                        ? std::string()
                        : absl::StrCat(", ", inserted->points_invalid, " not finite, ",
                                       inserted->points_outside, " beyond the map's bounds")));
  return Cancelled(Stage::kScan);
}

absl::StatusOr<InsertSummary> DesignationRun::ScanIntoMap(Stage stage, const ScanPlan& window,
                                                          StageTimer* timer) {
  absl::StatusOr<std::unique_ptr<MapWriter>> map = ports_.perception->BeginInsert();
  if (!map.ok()) return AtStage(stage, map.status());
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<int64_t> device_ns = ports_.devices->Scan(sensor_->id, window, **map, cancelled_);
  absl::StatusOr<InsertSummary> inserted = (*map)->Finish();
  timer->AddDevice(device_ns.ok() ? *device_ns : 0, StageTimer::Since(t0));
  if (absl::Status s = Cancelled(stage); !s.ok()) return s;
  if (!device_ns.ok()) return AtStage(stage, device_ns.status());
  if (!inserted.ok()) return AtStage(stage, inserted.status());
  return inserted;
}

void DesignationRun::ForgetSweep() { sweeps_->Forget(); }

absl::Status DesignationRun::LookAtUnseen(const std::vector<Eigen::Vector3d>& unseen_O,
                                          const Eigen::Isometry3d& X_OB, StageTimer* timer) {
  if (unseen_O.empty() || !sensor_) return absl::OkStatus();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : unseen_O) centre += p;
  centre /= static_cast<double>(unseen_O.size());
  double extent = options_.approach.cell_m;
  for (const Eigen::Vector3d& p : unseen_O) extent = std::max(extent, 2 * (p - centre).norm());
  ScanPlan window{.look_at_B = X_OB.inverse() * centre, .extent_m = extent};
  absl::StatusOr<InsertSummary> inserted = ScanIntoMap(Stage::kApproach, window, timer);
  if (!inserted.ok()) return inserted.status();
  ForgetSweep();  // the sensor now points elsewhere.
  Emit(Stage::kApproach,
       absl::StrCat("looked at the unseen ground along the way with ", sensor_->id, ": ",
                    inserted->points_inserted, " points into the map"));
  return absl::OkStatus();
}

}  // namespace designate::orchestration::internal
