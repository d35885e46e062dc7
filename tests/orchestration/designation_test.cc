// The Designate pipeline's decisions, over fakes of its three ports: the stages in order, each
// stage's failure with its code and message, cancellation at each stage, reusing a sweep against
// sweeping again, and the IK retry that finds the one solution with a collision-free path.

#include "libs/orchestration/designation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "libs/robot_model/urdf_parser.h"
#include "tests/orchestration/fake_ports.h"

namespace designate::orchestration {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class DesignationTest : public testing::FakePortsTest {
 protected:
  DesignationTest() { request_ = {.camera_id = "mast", .pixel = {320, 240}}; }

  absl::Status Run() {
    events_.clear();
    result_ = DesignationResult();
    return RunDesignation(
        request_, robot_, options_, Ports(), &sweeps_,
        [this](const Event& e) {
          events_.push_back(e);
          if (cancel_at_ && e.stage == *cancel_at_) cancelled_ = true;
        },
        [this] { return cancelled_; }, &result_);
  }

  std::vector<Stage> EventStages() const {
    std::vector<Stage> stages;
    for (const Event& e : events_) {
      if (stages.empty() || stages.back() != e.stage) stages.push_back(e.stage);
    }
    return stages;
  }

  DesignationOptions options_;
  DesignationRequest request_;
  SweepMemory sweeps_;
  std::vector<Event> events_;
  DesignationResult result_;
  std::optional<Stage> cancel_at_;
  bool cancelled_ = false;
};

TEST_F(DesignationTest, PlanOnlyRunsEveryStageInOrderAndMovesNothing) {
  ASSERT_TRUE(Run().ok());
  EXPECT_THAT(EventStages(),
              ElementsAre(Stage::kRay, Stage::kEstimate, Stage::kAim, Stage::kScan, Stage::kRefine,
                          Stage::kGoal, Stage::kIk, Stage::kPlan, Stage::kDone));
  EXPECT_EQ(log_.Count("Execute"), 0);
  EXPECT_FALSE(result_.executed);
  EXPECT_TRUE(result_.swept);
  ASSERT_NE(events_.back().result, nullptr);
  // The camera pose is the one at the frame's stamp: the mount's 0.5 m up the base.
  EXPECT_TRUE(result_.X_BC.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  ASSERT_TRUE(result_.refined.has_value());
  EXPECT_TRUE(result_.refined->p_FoPoi_F.isApprox(Eigen::Vector3d(0.75, 0, 0.5)));
  EXPECT_DOUBLE_EQ(kinematics_.goal_standoff_m, kDefaultStandoffM);
  // IK starts from the arm's joints only, and the zone the hand may touch is around the POI.
  EXPECT_THAT(kinematics_.ik_current.names, ElementsAre("shoulder", "elbow"));
  EXPECT_TRUE(kinematics_.last_request.allowed_zone_center_B.isApprox(result_.refined->p_FoPoi_F));
  EXPECT_DOUBLE_EQ(kinematics_.last_request.allowed_zone_radius_m,
                   kDefaultStandoffM + options_.allowed_zone_extra_m);
  EXPECT_EQ(result_.path.points.size(), 2u);
  EXPECT_EQ(result_.stage_times.size(), 8u);  // RAY .. PLAN, each once.
}

// PLAN asks the map only for what the arm can touch: the voxels within its collision reach of
// the workspace centre (the map is the base frame here); without a reach, the whole map.
TEST_F(DesignationTest, PlanAsksForTheVoxelsWithinTheArmsCollisionReach) {
  robot_.bounds.workspace_center_B = {0.1, 0, 0.3};
  robot_.bounds.collision_radius_m = 1.2;
  ASSERT_TRUE(Run().ok());
  ASSERT_EQ(perception_.voxels_within.size(), 1u);
  EXPECT_TRUE(perception_.voxels_within[0].p_MoC_M.isApprox(Eigen::Vector3d(0.1, 0, 0.3)));
  EXPECT_DOUBLE_EQ(perception_.voxels_within[0].radius_m, 1.2);
  robot_.bounds.collision_radius_m = 0;
  ASSERT_TRUE(Run().ok());
  EXPECT_DOUBLE_EQ(perception_.voxels_within.back().radius_m, 0.0);
}

TEST_F(DesignationTest, ExecuteMovesAlongThePlannedPathAndReportsProgress) {
  request_.execute = true;
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(devices_.executed_points, 2);
  EXPECT_TRUE(result_.executed);
  std::vector<std::string> moves;
  for (const Event& e : events_) {
    if (e.stage == Stage::kMove) moves.push_back(e.message);
  }
  EXPECT_THAT(moves, ElementsAre("moving: 20%", "moving: 50%", "moving: 70%", "moving: 100%"));
  EXPECT_EQ(events_.back().message, "done: the arm is at the goal");
}

TEST_F(DesignationTest, TheSweepCoversAtLeastTheMinimumRangeAndAimsAtTheWindow) {
  perception_.window.tilt_range = 0.001;
  ASSERT_TRUE(Run().ok());
  EXPECT_DOUBLE_EQ(devices_.aimed_pan, 0.3);
  EXPECT_DOUBLE_EQ(devices_.aimed_tilt, 0.5);
  EXPECT_DOUBLE_EQ(devices_.scanned_range, options_.min_sweep_range_rad);
  // AIM's device time is the PTU's, as the device reported it.
  for (const StageTime& t : result_.stage_times) {
    if (t.stage == Stage::kAim) {
      EXPECT_EQ(t.device_ns, devices_.aim_device_ns);
    }
    if (t.stage == Stage::kScan) {
      EXPECT_EQ(t.device_ns, 2'000'000'000);
    }
  }
}

struct FailureCase {
  std::string call;
  absl::Status status;
  std::string prefix;  // the message starts with the stage.
};
void PrintTo(const FailureCase& c, std::ostream* os) { *os << c.call; }

class StageFailureTest : public DesignationTest,
                         public ::testing::WithParamInterface<FailureCase> {};

TEST_P(StageFailureTest, FailsWithTheCallsCodeAtItsStageAndGoesNoFurther) {
  const FailureCase& c = GetParam();
  failures_.Set(c.call, c.status);
  request_.execute = true;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), c.status.code()) << status;
  EXPECT_THAT(std::string(status.message()), StartsWith(c.prefix + ": "));
  EXPECT_THAT(std::string(status.message()), HasSubstr(std::string(c.status.message())));
  // Nothing after the failing call, but closing the insertion a failed sweep had opened.
  EXPECT_EQ(log_.calls.back(), c.call == "Scan" ? "InsertFinish" : c.call);
  EXPECT_EQ(log_.Count("Execute"), c.call == "Execute" ? 1 : 0);
  EXPECT_FALSE(result_.executed);
}

INSTANTIATE_TEST_SUITE_P(
    EveryCall, StageFailureTest,
    ::testing::Values(
        FailureCase{"GetCamera", absl::NotFoundError("gateway: unknown camera 'mast'"), "RAY"},
        FailureCase{"GetJointState", absl::UnavailableError("gateway: down"), "RAY"},
        FailureCase{"PixelToRay", absl::InvalidArgumentError("perception: pixel outside"), "RAY"},
        FailureCase{"EstimatePoi", absl::UnavailableError("perception: down"), "ESTIMATE"},
        FailureCase{"PlanScan", absl::InvalidArgumentError("perception: no pan joint"), "AIM"},
        FailureCase{"Aim", absl::FailedPreconditionError("gateway: stopped"), "AIM"},
        FailureCase{"BeginInsert", absl::UnavailableError("perception: down"), "SCAN"},
        FailureCase{"Scan", absl::UnavailableError("gateway: lidar lost"), "SCAN"},
        FailureCase{"InsertFinish", absl::InvalidArgumentError("perception: bad layout"), "SCAN"},
        FailureCase{"CastRefined", absl::UnavailableError("perception: down"), "REFINE"},
        FailureCase{"ComputeGoalPose", absl::InvalidArgumentError("kinematics: bad POI"), "GOAL"},
        FailureCase{"SolveIk", absl::OutOfRangeError("kinematics: unreachable"), "IK"},
        FailureCase{"GetOccupiedVoxels", absl::UnavailableError("perception: down"), "PLAN"},
        FailureCase{"PlanPath", absl::UnavailableError("kinematics: down"), "PLAN"},
        FailureCase{"Execute", absl::FailedPreconditionError("gateway: stopped"), "MOVE"}),
    [](const auto& param_info) { return param_info.param.call; });

TEST_F(DesignationTest, NothingAlongTheRayInsideTheSphereIsOutOfReach) {
  perception_.refined_hits = false;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("REFINE: nothing along the ray within the arm's reach"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("radius 1 m at 1.1 m"));
  EXPECT_EQ(log_.Count("ComputeGoalPose"), 0);
}

TEST_F(DesignationTest, AnUnsurePointBeyondTheReachIsOutOfReachNotClickAgain) {
  perception_.refined_distance_m = 1.3;  // past the sphere's segment end at 1.1 m.
  perception_.refined_fitted = false;
  absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(status.message()), StartsWith("REFINE: the first points along the ray"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("out of reach"));
  // Within reach, the same unsure point asks for another click.
  perception_.refined_distance_m = 1.0;
  status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("click again"));
  // A surface found beyond the segment's end is left to IK (the standoff may bring it in).
  perception_.refined_distance_m = 1.3;
  perception_.refined_fitted = true;
  EXPECT_TRUE(Run().ok());
}

TEST_F(DesignationTest, NothingAlongTheRayToTheGroundAsksForARescan) {
  perception_.refined_hits = false;
  perception_.estimate_source = EstimateSource::kGround;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("rescan, or click again"));
  EXPECT_THAT(std::string(status.message()),
              HasSubstr("REFINE: perception: nothing along the ray"));
}

TEST_F(DesignationTest, NoIkSolutionIsOutOfRange) {
  kinematics_.solution_count = 0;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(status.message(), "IK: kinematics: no solution");
}

class CancelTest : public DesignationTest, public ::testing::WithParamInterface<Stage> {};
}  // namespace
// gtest prints a stage by its name (in this namespace, where it looks for PrintTo).
void PrintTo(Stage stage, std::ostream* os) { *os << StageName(stage); }
namespace {

TEST_P(CancelTest, CancellingDuringAStageEndsTheDesignationThere) {
  cancel_at_ = GetParam();
  request_.execute = true;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kCancelled) << status;
  EXPECT_THAT(std::string(status.message()), StartsWith(std::string(StageName(GetParam())) + ": "));
  EXPECT_NE(EventStages().back(), Stage::kDone);
  EXPECT_EQ(EventStages().back(), GetParam());
  if (GetParam() != Stage::kMove) {
    EXPECT_EQ(log_.Count("Execute"), 0);
  }
  EXPECT_FALSE(result_.executed);
}

INSTANTIATE_TEST_SUITE_P(EveryStage, CancelTest,
                         ::testing::Values(Stage::kRay, Stage::kEstimate, Stage::kAim, Stage::kScan,
                                           Stage::kRefine, Stage::kGoal, Stage::kIk, Stage::kPlan,
                                           Stage::kMove),
                         [](const auto& param_info) {
                           return std::string(StageName(param_info.param));
                         });

TEST_F(DesignationTest, AFreshCoveringSweepWithAHitIsReused) {
  ASSERT_TRUE(Run().ok());
  ASSERT_EQ(log_.Count("Scan"), 1);
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 1);  // the second designation swept nothing.
  EXPECT_EQ(log_.Count("Aim"), 1);
  EXPECT_FALSE(result_.swept);
  bool said = false;
  for (const Event& e : events_) said |= e.message.find("skipped the sweep") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST_F(DesignationTest, ASweepIsNotReusedWhenStaleElsewhereEmptyOrDisabled) {
  ASSERT_TRUE(Run().ok());
  perception_.window.pan = 0.5;  // aimed elsewhere.
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 2);
  perception_.paper_hits = false;  // the map lost the hit (a perception restart, a ClearMap).
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 3);
  perception_.paper_hits = true;
  devices_.stamp_ns += static_cast<int64_t>((options_.reuse_age_s + 1) * 1e9);  // too old.
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 4);
  options_.reuse_age_s = 0;  // reuse off.
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 5);
  EXPECT_TRUE(result_.swept);
}

TEST_F(DesignationTest, OnlyTheThirdIkSolutionHasAPathAndTheRetryFindsIt) {
  kinematics_.outcomes = {{0, PlanOutcome::kInvalidGoal}, {1, PlanOutcome::kTimeout}};
  request_.execute = true;
  ASSERT_TRUE(Run().ok());
  EXPECT_THAT(kinematics_.planned_goals, ElementsAre(0, 1, 2));
  ASSERT_TRUE(result_.joint_solution.has_value());
  EXPECT_DOUBLE_EQ(result_.joint_solution->positions[0], 2.0);  // the third, not the nearest.
  EXPECT_DOUBLE_EQ(result_.path.points.back().positions[0], 2.0);
  EXPECT_TRUE(result_.executed);
}

TEST_F(DesignationTest, NoPathToAnyTriedSolutionIsAbortedNamingEach) {
  kinematics_.solution_count = 5;
  kinematics_.outcomes = {
      {0, PlanOutcome::kInvalidGoal}, {1, PlanOutcome::kTimeout}, {2, PlanOutcome::kApproximate}};
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kAborted);
  EXPECT_THAT(kinematics_.planned_goals, ElementsAre(0, 1, 2));  // max_solutions_tried.
  EXPECT_THAT(std::string(status.message()), HasSubstr("solution 1: INVALID_GOAL"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("solution 3: APPROXIMATE"));
}

TEST_F(DesignationTest, AnInvalidStartEndsTheSearch) {
  kinematics_.outcomes = {{0, PlanOutcome::kInvalidStart}};
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("PLAN: kinematics: the arm's start is invalid"));
  EXPECT_THAT(kinematics_.planned_goals, ElementsAre(0));
}

TEST_F(DesignationTest, BadRequestsAndOptionsChangeNothing) {
  request_.standoff_m = -0.1;
  EXPECT_EQ(Run().code(), absl::StatusCode::kInvalidArgument);
  request_.standoff_m = 0;
  request_.pixel = {std::nan(""), 3};
  EXPECT_EQ(Run().code(), absl::StatusCode::kInvalidArgument);
  request_.pixel = {1, 2};
  options_.max_solutions_tried = 0;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("max_solutions_tried"));
  EXPECT_TRUE(log_.calls.empty());
  EXPECT_TRUE(events_.empty());
}

TEST_F(DesignationTest, AStaleFrameStampIsOutOfRangeAtRay) {
  request_.frame_stamp_ns = 1;  // longer before the joints now than the history keeps (60 s).
  devices_.stamp_ns = 200'000'000'000;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("RAY: the robot's state at the frame's capture time 1 is not known"));
  EXPECT_EQ(log_.Count("GetJointStateAt"), 0);  // what the devices kept could not be kept here.
}

// One rule for every camera: a camera that no joint moves (fixed to the base) is refused a stamp
// the history does not cover as a moving one is, since where the robot stood then is unknown.
TEST_F(DesignationTest, AStaleStampIsRefusedForACameraNoJointMoves) {
  ASSERT_TRUE(
      history_->AddStaticTransform("base", "fixed_camera", Eigen::Isometry3d::Identity()).ok());
  devices_.camera_frame = "fixed_camera";
  devices_.stamp_ns = 200'000'000'000;
  ASSERT_TRUE(Run().ok());  // now: fine.
  request_.frame_stamp_ns = 1;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(status.message()), HasSubstr("is not known"));
  EXPECT_THAT(EventStages(), ElementsAre());  // nothing got past RAY.
}

// The fakes' two-link arm (kTwoLinkUrdf) on a cart: odom -> base by x, y and yaw joints.
std::string CartUrdf() {
  std::string urdf = testing::kTwoLinkUrdf;
  const size_t body = urdf.find('>') + 1;  // past <robot ...>.
  urdf.insert(body, R"(
  <link name="odom"/><link name="x_link"/><link name="y_link"/>
  <joint name="base_x" type="prismatic"><parent link="odom"/><child link="x_link"/>
    <axis xyz="1 0 0"/><limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="base_y" type="prismatic"><parent link="x_link"/><child link="y_link"/>
    <axis xyz="0 1 0"/><limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="base_yaw" type="continuous"><parent link="y_link"/><child link="base"/>
    <axis xyz="0 0 1"/></joint>)");
  return urdf;
}

// A click on a frame captured before the base drove is the ray the camera saw then, where it
// stood then, re-expressed in the arm base frame B as it stands now.
TEST_F(DesignationTest, AFrameFromBeforeADriveIsTheRayTheCameraSawThen) {
  history_ =
      *robot_model::TransformBuffer::Create(*robot_model::ParseUrdf(CartUrdf()), {.history_s = 60});
  robot_.history = history_.get();
  robot_.map_frame = "odom";
  devices_.stamp_ns = 10'000'000'000;
  const int64_t before = devices_.stamp_ns - 2'000'000'000;
  ASSERT_TRUE(history_
                  ->AddJointState(before, {"base_x", "base_y", "base_yaw", "shoulder", "elbow"},
                                  {0, 0, 0, 0.1, 0.2})
                  .ok());
  // Then the cart drove 1 m along odom's x and turned to face odom's +y.
  ASSERT_TRUE(history_
                  ->AddJointState(devices_.stamp_ns - 1'000'000'000,
                                  {"base_x", "base_y", "base_yaw"}, {1.0, 0, M_PI / 2})
                  .ok());
  request_.frame_stamp_ns = before;
  ASSERT_TRUE(Run().ok());
  // The camera stood at (0, 0, 0.5) in odom looking along odom's +x (the fake ray is B's +x):
  // from B now, at (1, 0) facing +y, that is (0, 1, 0.5) looking along -y.
  EXPECT_TRUE(result_.X_BC.translation().isApprox(Eigen::Vector3d(0, 1, 0.5), 1e-9))
      << result_.X_BC.translation().transpose();
  ASSERT_NE(events_.front().ray, std::nullopt);
  EXPECT_TRUE(events_.front().ray->origin.isApprox(Eigen::Vector3d(0, 1, 0.5), 1e-9));
  EXPECT_TRUE(events_.front().ray->direction.isApprox(Eigen::Vector3d(0, -1, 0), 1e-9));

  // A click on the latest frame is the camera where it is now.
  request_.frame_stamp_ns = 0;
  ASSERT_TRUE(Run().ok());
  EXPECT_TRUE(result_.X_BC.translation().isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-9));
  EXPECT_TRUE(events_.front().ray->direction.isApprox(Eigen::Vector3d(1, 0, 0), 1e-9));
}

// A pixel showing the robot's own body is refused at RAY naming the link, before any device
// moves; the ray misses the body once the arm has turned it away.
TEST_F(DesignationTest, AClickOnTheRobotItselfIsRefusedNamingTheLink) {
  constexpr char kWithBody[] = R"(<robot name="two_link">
    <link name="base"/><link name="upper"/><link name="camera"/>
    <link name="fore"><collision><origin xyz="0.5 0 0.5"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="elbow" type="revolute"><parent link="base"/><child link="fore"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="camera_mount" type="fixed"><parent link="upper"/><child link="camera"/>
      <origin xyz="0 0 0.5"/></joint>
  </robot>)";
  history_ =
      *robot_model::TransformBuffer::Create(*robot_model::ParseUrdf(kWithBody), {.history_s = 60});
  robot_.history = history_.get();
  // The fake devices hold the elbow at 0.2 rad: the box at 0.5 m turned 0.2 rad stands 4 cm off
  // the ray along B's +x, so the ray passes it.
  ASSERT_TRUE(Run().ok());
  // A frame from when the elbow was at 0: the box stood on the ray, 0.45 m from the camera.
  devices_.stamp_ns = 10'000'000'000;
  ASSERT_TRUE(history_->AddJointState(devices_.stamp_ns - 1'000'000'000, {"elbow"}, {0.0}).ok());
  ASSERT_TRUE(history_->AddJointState(devices_.stamp_ns - 900'000'000, {"elbow"}, {0.2}).ok());
  request_.frame_stamp_ns = devices_.stamp_ns - 1'000'000'000;
  log_.calls.clear();
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("RAY: the pixel (320, 240) shows the robot's own fore, 0.45 m from the "
                         "camera: click on the object, not the robot"));
  EXPECT_EQ(log_.Count("Aim"), 0);
  EXPECT_EQ(log_.Count("Scan"), 0);
  EXPECT_EQ(log_.Count("EstimatePoi"), 0);
}

// A frame captured before the pipeline's history began (the orchestrator started after it): the
// camera pose comes from the joints the device layer kept for the frame's stamp.
TEST_F(DesignationTest, AFrameFromBeforeTheHistoryTakesItsJointsFromTheDevices) {
  request_.frame_stamp_ns = devices_.stamp_ns - 500'000'000;
  devices_.past_shoulder = 0.7;
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("GetJointStateAt"), 1);
  EXPECT_EQ(result_.camera_stamp_ns, request_.frame_stamp_ns);
  const Eigen::AngleAxisd R_BC(result_.X_BC.rotation());
  EXPECT_NEAR(R_BC.angle(), 0.7, 1e-9);

  // When the devices keep nothing from then either, both histories are named.
  devices_.oldest_joint_stamp_ns = devices_.stamp_ns;
  request_.frame_stamp_ns = 100'000'000;  // before both.
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(status.message()), HasSubstr("outside the kept joint-state history"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("the devices' history: time"));
}

RangeSensorInfo Sensor(const std::string& id, geometry::SensorKind kind) {
  return {.id = id, .kind = kind, .frame_id = id + "_frame", .mount_link = "base"};
}

bool Said(const std::vector<Event>& events, Stage stage, const std::string& text) {
  for (const Event& e : events) {
    if (e.stage == stage && e.message.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST_F(DesignationTest, AFixedSensorThatSeesTheSegmentSkipsTheAimAndTakesOneFrame) {
  robot_.sensors = {Sensor("depth_camera", geometry::SensorKind::kFixed3d)};
  robot_.ptu_joint_names = {"pan", "tilt"};
  perception_.window = {.aim = false, .message = "depth_camera already sees the segment"};
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Aim"), 0);
  EXPECT_EQ(log_.Count("Scan"), 1);
  EXPECT_EQ(devices_.scanned_sensor, "depth_camera");
  EXPECT_THAT(perception_.planned_ptu_joints, ElementsAre("pan", "tilt"));
  EXPECT_TRUE(Said(events_, Stage::kAim, "skipped: depth_camera already sees the segment"));
  EXPECT_TRUE(Said(events_, Stage::kScan, "took one frame of depth_camera"));
  ASSERT_TRUE(result_.sensor.has_value());
  EXPECT_EQ(result_.sensor->id, "depth_camera");
}

TEST_F(DesignationTest, ASensorThatCannotSeeTheObjectEndsAtAimNamingIt) {
  robot_.sensors = {Sensor("depth_camera", geometry::SensorKind::kFixed3d)};
  perception_.plans["depth_camera"] =
      absl::FailedPreconditionError("perception: the object is outside depth_camera's view");
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("AIM: perception: the object is outside depth_camera's view"));
  EXPECT_EQ(log_.Count("Aim") + log_.Count("Scan"), 0) << "nothing moved";
}

TEST_F(DesignationTest, OfSeveralSensorsTheOneNeedingLeastDeviceWorkIsUsed) {
  robot_.sensors = {Sensor("lidar", geometry::SensorKind::kSwept2d),
                    Sensor("ptu_rgbd", geometry::SensorKind::kPointed3d),
                    Sensor("depth_camera", geometry::SensorKind::kFixed3d)};
  perception_.plans["ptu_rgbd"] = ScanPlan{.pan = 0.4, .tilt_center = 0.1, .aim = true};
  perception_.plans["depth_camera"] =
      absl::FailedPreconditionError("the object is outside depth_camera's view");
  ASSERT_TRUE(Run().ok());
  EXPECT_THAT(perception_.planned_sensors, ElementsAre("lidar", "ptu_rgbd", "depth_camera"));
  EXPECT_EQ(devices_.scanned_sensor, "ptu_rgbd") << "pointing beats sweeping";
  EXPECT_EQ(devices_.aimed_pan, 0.4);
  EXPECT_TRUE(Said(events_, Stage::kAim, "pointed ptu_rgbd at the estimate"));
  // When every sensor refuses, the refusal names each.
  perception_.plans["lidar"] = absl::FailedPreconditionError("lidar cannot");
  perception_.plans["ptu_rgbd"] = absl::FailedPreconditionError("ptu_rgbd cannot");
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("lidar cannot; ptu_rgbd cannot; "));
}

TEST_F(DesignationTest, AStreamingSensorIsNeverScannedTheMapNeedsAFrameAfterTheClick) {
  robot_.sensors = {Sensor("lidar", geometry::SensorKind::kSwept2d),
                    Sensor("lidar3d", geometry::SensorKind::kContinuous3d)};
  perception_.plans["lidar3d"] = ScanPlan{.aim = false, .message = "sees the segment"};
  // The click is "now" (no stamp): the joints read at RAY, 1 ms after devices_.stamp_ns.
  perception_.newest_scan_stamp_ns = devices_.stamp_ns + 51'000'000;  // 50 ms after the click.
  const absl::Status streamed = Run();
  ASSERT_TRUE(streamed.ok()) << streamed;
  EXPECT_EQ(log_.Count("Aim") + log_.Count("Scan"), 0) << "the stream needs no device call";
  EXPECT_TRUE(Said(events_, Stage::kAim, "skipped: lidar3d streams continuously"));
  EXPECT_TRUE(
      Said(events_, Stage::kScan, "used lidar3d's stream: the map holds a frame 0.05 s newer"));
  ASSERT_TRUE(result_.sensor.has_value());
  EXPECT_EQ(result_.sensor->id, "lidar3d");
  // Only frames from before the click: SCAN waits, then gives up naming the sensor.
  perception_.newest_scan_stamp_ns = 1;
  options_.stream_wait_s = 0.1;
  const absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("SCAN: no frame of lidar3d newer than the click reached the map"));
}

TEST_F(DesignationTest, AFrameIsReusedOnlyWhenTakenAfterTheClickedFrame) {
  robot_.sensors = {Sensor("depth_camera", geometry::SensorKind::kFixed3d)};
  perception_.window = {.aim = false, .message = "depth_camera already sees the segment"};
  ASSERT_TRUE(Run().ok());
  ASSERT_EQ(log_.Count("Scan"), 1);
  // A click on a frame captured before the last frame was taken: that frame serves.
  ASSERT_TRUE(sweeps_.last().has_value());
  request_.frame_stamp_ns = sweeps_.last()->stamp_ns;
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 1);
  EXPECT_FALSE(result_.swept);
  // A click on a newer frame (the object may have moved since): a new frame.
  request_.frame_stamp_ns = sweeps_.last()->stamp_ns + 1;
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(log_.Count("Scan"), 2);
  EXPECT_TRUE(result_.swept);
}

TEST_F(DesignationTest, APoiThatIsNotSureEndsAtRefineAskingForAnotherClick) {
  perception_.refined_fitted = false;  // the paper point: no surface fits.
  absl::Status status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()),
              StartsWith("REFINE: cannot tell the clicked surface from what is around it"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("click again"));
  EXPECT_EQ(log_.Count("ComputeGoalPose"), 0) << "no goal from an unsure POI";
  perception_.refined_fitted = true;
  perception_.refined_confidence = 0.1;  // below the default 0.2.
  status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("confidence 0.1 < 0.2"));
  options_.min_confidence = 0.05;
  EXPECT_TRUE(Run().ok());
  options_.min_confidence = 1.5;
  EXPECT_EQ(Run().code(), absl::StatusCode::kInvalidArgument);
  options_.min_confidence = 0.05;
  perception_.refined_incidence_rad = 80 * M_PI / 180;  // grazing, past the default 75 deg.
  status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), StartsWith("REFINE: the ray grazes the surface"));
  options_.max_incidence_deg = 85;
  EXPECT_TRUE(Run().ok());
  perception_.refined_passed_m = 0.5;  // found well past points that fit no surface.
  status = Run();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(status.message()), HasSubstr("may be behind the clicked object"));
  options_.max_passed_m = 1.0;
  EXPECT_TRUE(Run().ok());
}

}  // namespace
}  // namespace designate::orchestration
