// APPROACH: with a mobile base, where to stand for the arm to reach the POI (approach.h chooses
// the candidates and judges the drives), looks at unseen ground, the drive, and the second pass
// from where the base stopped.

#include <algorithm>
#include <cmath>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "libs/orchestration/designation_run.h"

namespace designate::orchestration::internal {

absl::StatusOr<geometry::Pose2d> DesignationRun::BasePose(const JointState& joints) const {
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
absl::Status DesignationRun::Approach(double standoff_m, const absl::Status& from_here) {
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
  const Eigen::Vector3d p_OPoi = *X_OB * result_->refined->p_FoPoi_F;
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
  absl::StatusOr<Search> searched =
      SearchWithLooks(*now, candidates, *X_OB, *X_BaseB, standoff_m, &timer);
  if (!searched.ok()) return searched.status();
  const Search& search = *searched;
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

// The search of Approach, and the looks at unseen ground between its rounds (above).
absl::StatusOr<DesignationRun::Search> DesignationRun::SearchWithLooks(
    const geometry::Pose2d& now, const std::vector<ApproachCandidate>& candidates,
    const Eigen::Isometry3d& X_OB, const Eigen::Isometry3d& X_BaseB, double standoff_m,
    StageTimer* timer) {
  Search search;
  std::vector<int8_t> reachable(candidates.size(), -1);
  std::vector<Eigen::Vector3d> looked_at_O;  // unseen ground the sensor was aimed at.
  int blind_said = 0;                        // blind cells the events have told of.
  for (int look = 0;; ++look) {
    absl::StatusOr<GroundMap> ground = GroundNow(now);
    if (!ground.ok()) return ground.status();
    if (const int blind = ground->AcceptBlind(looked_at_O, now, Footprint()); blind > blind_said) {
      blind_said = blind;
      Emit(Stage::kApproach,
           absl::StrFormat("%d cells of %.2f m of ground beside the robot count as seen: %s cannot "
                           "see them from here (approach.blind_zone_m %.2f m)",
                           blind, options_.approach.cell_m, sensor_ ? sensor_->id : "the sensor",
                           options_.approach.blind_zone_m));
    }
    absl::StatusOr<Search> found =
        SearchApproach(*ground, now, candidates, X_BaseB, standoff_m, &reachable);
    if (!found.ok()) return found.status();
    search = *std::move(found);
    if (search.chosen || !search.refusal || look >= options_.approach.max_looks) break;
    // Where would a look open a way? The best route if the unseen ground were only ground.
    absl::StatusOr<Search> hoped = SearchApproach(ground->Optimistic(looked_at_O), now, candidates,
                                                  X_BaseB, standoff_m, &reachable);
    if (!hoped.ok()) return hoped.status();
    if (!hoped->chosen) break;  // obstacles alone block every way: no look can help.
    const std::vector<Eigen::Vector3d> unseen = ground->Unseen(now, *hoped->chosen, Footprint());
    if (unseen.empty()) break;
    if (absl::Status looked = LookAtUnseen(unseen, X_OB, timer); !looked.ok()) return looked;
    looked_at_O.insert(looked_at_O.end(), unseen.begin(), unseen.end());
    // A look takes seconds of device time, and the joint history keeps a bounded window: the
    // next lookups use the joints now (the base and the arm have not moved; the PTU has).
    absl::StatusOr<JointState> joints = JointsNow(Stage::kApproach);
    if (!joints.ok()) return joints.status();
    now_ = *std::move(joints);
  }
  return search;
}

// Candidates in drive-time order, each whose IK the arm has: the straight drive when the map
// shows it free, else a route round through one via point. The fastest route found wins; the
// search stops once no later candidate could beat it. The first candidate the map refused (with
// no route round) is kept for the refusal.
absl::StatusOr<DesignationRun::Search> DesignationRun::SearchApproach(
    const GroundMap& ground, const geometry::Pose2d& now,
    const std::vector<ApproachCandidate>& candidates, const Eigen::Isometry3d& X_BaseB,
    double standoff_m, std::vector<int8_t>* reachable) {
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

absl::Status DesignationRun::DriveOrSuggest(const geometry::Pose2d& now, const ApproachRoute& route,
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
absl::Status DesignationRun::DrawingOf(const geometry::Pose2d& now, ApproachPlan* plan) const {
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

absl::StatusOr<bool> DesignationRun::ReachableFrom(const geometry::Pose2d& pose,
                                                   const Eigen::Isometry3d& X_BaseB,
                                                   double standoff_m) {
  const Eigen::Isometry3d X_OB_there = ArmBaseInOdom(pose, X_BaseB);
  absl::StatusOr<Eigen::Isometry3d> X_OB =
      Lookup(Stage::kApproach, robot_.base->odom_frame, robot_.base_frame, now_.stamp_ns);
  if (!X_OB.ok()) return X_OB.status();
  const Eigen::Vector3d p_BtPoi = X_OB_there.inverse() * (*X_OB * result_->refined->p_FoPoi_F);
  absl::StatusOr<bool> reachable = HasIkSolution(*ports_.kinematics, p_BtPoi, standoff_m, current_);
  if (!reachable.ok()) return AtStage(Stage::kApproach, reachable.status());
  return reachable;
}

// What the map says of the ground now, in the odometry frame, with the robot standing at
// `standing`.
absl::StatusOr<GroundMap> DesignationRun::GroundNow(const geometry::Pose2d& standing) {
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
absl::Status DesignationRun::Drive(const ApproachPlan& plan, StageTimer* timer) {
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
std::optional<GroundMap::Verdict> DesignationRun::BlockedAhead(
    const std::vector<geometry::Pose2d>& legs, size_t leg) {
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
absl::Status DesignationRun::AgainFromHere(double standoff_m) {
  absl::StatusOr<JointState> now = JointsNow(Stage::kApproach);
  if (!now.ok()) return now.status();
  const Eigen::Vector3d p_MPoi = X_MB_ * result_->refined->p_FoPoi_F;
  now_ = *std::move(now);
  data_after_ns_ = now_.stamp_ns;
  ForgetSweep();  // what it covered was seen from elsewhere.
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
  ray_B_ = {.frame_id = robot_.base_frame,
            .origin = X_BC->translation(),
            .direction = towards.normalized()};
  emit_(Event{.stage = Stage::kRay,
              .message = "after the approach: a ray from the camera's new pose through the POI",
              .ray = ray_B_});
  for (absl::Status (DesignationRun::*stage)() :
       {&DesignationRun::Estimate, &DesignationRun::Acquire, &DesignationRun::Refine}) {
    if (absl::Status s = (this->*stage)(); !s.ok()) return s;
  }
  if (absl::Status s = Goal(standoff_m); !s.ok()) return s;
  return Reach(standoff_m);
}

}  // namespace designate::orchestration::internal
