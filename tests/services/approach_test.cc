// APPROACH end to end over the four services in one in-process server, on the built-in rig's
// cart at time_scale 0: objects beyond the arm's reach are suggested an approach, reached after
// one, refused when the way is blocked; Stop and a lost client stop the base; the map keeps its
// scans through a drive; a rig without a base behaves as before.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "absl/strings/match.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "proto/wire/convert.h"
#include "tests/services/in_process_stack.h"
#include "tests/services/sim_truth.h"
#include "tests/support/wait.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

std::string Said(const std::vector<v1::DesignateEvent>& events) {
  std::string said;
  for (const v1::DesignateEvent& e : events)
    said += v1::Stage_Name(e.stage()) + ": " + e.message() + "\n";
  return said;
}

class ApproachTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(""); }
  void Start(const std::string& gateway_keys, double time_scale = 0.0,
             const std::string& orchestrator_keys = "") {
    server_.reset();
    peers_.SetAll(nullptr);
    chassis::ChassisConfig config;
    config.document =
        YAML::Load("{hardware_gateway: {time_scale: " + std::to_string(time_scale) +
                   (gateway_keys.empty() ? "" : ", " + gateway_keys) +
                   "}, orchestrator: {audit_db: ':memory:'" +
                   (orchestrator_keys.empty() ? "" : ", " + orchestrator_keys) + "}}");
    server_ = testing::StartFourServices(config, &peers_);
    stub_ = v1::Orchestrator::NewStub(server_->InProcessChannel());
    gateway_ = v1::HardwareGateway::NewStub(server_->InProcessChannel());
    perception_ = v1::Perception::NewStub(server_->InProcessChannel());
    model_ = testing::DescribedModel(*gateway_);
  }

  v1::DesignateRequest Request(const Eigen::Vector3d& p_W, bool execute, bool drive) {
    const testing::Click click = testing::ClickOn(*gateway_, *model_, p_W);
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = click.pixel;
    request.set_execute(execute);
    request.set_allow_base_motion(drive);
    request.set_client_id("ocu-1");
    return request;
  }
  grpc::Status Designate(const v1::DesignateRequest& request,
                         std::vector<v1::DesignateEvent>* events) {
    grpc::ClientContext context;
    auto reader = stub_->Designate(&context, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) events->push_back(event);
    return reader->Finish();
  }
  v1::BaseState Base() {
    grpc::ClientContext context;
    v1::BaseState state;
    EXPECT_TRUE(gateway_->GetBaseState(&context, {}, &state).ok());
    return state;
  }
  static const v1::DesignateEvent* Find(const std::vector<v1::DesignateEvent>& events,
                                        v1::Stage stage) {
    for (const auto& e : events) {
      if (e.stage() == stage && e.has_approach()) return &e;
    }
    return nullptr;
  }

  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<v1::Perception::Stub> perception_;
  std::unique_ptr<robot_model::RobotModel> model_;
};

// The ball lies beyond the arm's reach from where the cart stands. Plan-only and execute without
// the flag end OUT_OF_RANGE with the suggestion and move nothing; with both, the cart drives,
// the sensor looks again, and the tool point ends within 1 cm of the goal (FK).
TEST_F(ApproachTest, TheBallIsReachedAfterAnApproach) {
  const Eigen::Vector3d p_W(1.45, 0.0, 0.18);  // the ball's top.
  for (const bool execute : {false, true}) {
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(Request(p_W, execute, false), &events);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << Said(events);
    EXPECT_THAT(status.error_message(), HasSubstr("APPROACH: out of the arm's reach from here"));
    EXPECT_THAT(status.error_message(), HasSubstr("m forward"));
    const v1::DesignateEvent* approach = Find(events, v1::APPROACH);
    ASSERT_NE(approach, nullptr) << Said(events);
    EXPECT_GT(approach->approach().distance_m(), 0.05);
    EXPECT_FALSE(approach->approach().driven());
    const v1::BaseState still = Base();
    EXPECT_EQ(still.pose().x(), 0.0);
    EXPECT_EQ(still.pose().y(), 0.0);
    EXPECT_FALSE(still.moving());
  }
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request(p_W, true, true), &events);
  ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << Said(events);
  const v1::DesignateResult& result = events.back().result();
  ASSERT_TRUE(result.has_approach());
  EXPECT_TRUE(result.approach().driven());
  EXPECT_TRUE(result.executed());
  const v1::BaseState moved = Base();
  EXPECT_NEAR(moved.pose().x(), result.approach().goal().x(), 1e-6);
  EXPECT_NEAR(moved.pose().y(), result.approach().goal().y(), 1e-6);
  EXPECT_GT(moved.covariance(0), 0.0);  // odometry grows less sure as it drives.
  const Eigen::Vector3d goal(result.goal_pose().position().x(), result.goal_pose().position().y(),
                             result.goal_pose().position().z());
  EXPECT_LT((testing::ToolPosition(*gateway_, *model_) - goal).norm(), 0.01);
  // The POI refined after the drive, in the arm base frame there, lies on the ball.
  const Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                                result.refined_poi().point().z());
  const Eigen::VectorXd q = testing::JointsOf(*model_, testing::StateOf(*gateway_));
  const Eigen::Vector3d p_WPoi =
      model_->CalcLinkPose(*model_->FindLink("arm_base_link"), q) * refined;
  EXPECT_NEAR((p_WPoi - Eigen::Vector3d(1.45, 0.0, 0.09)).norm(), 0.09, 0.02) << p_WPoi.transpose();
  // The drawing shares the camera pose's frame, the arm base where it stands now: the outline
  // lies around where the cart stopped.
  const Eigen::Isometry3d X_WB = model_->CalcLinkPose(*model_->FindLink("arm_base_link"), q);
  ASSERT_EQ(result.approach().outline_size(), 4);
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  for (const v1::Point& p : result.approach().outline())
    centre_W += X_WB * Eigen::Vector3d(p.x(), p.y(), p.z()) / 4;
  EXPECT_NEAR(centre_W.x(), moved.pose().x(), 1e-3);
  EXPECT_NEAR(centre_W.y(), moved.pose().y(), 1e-3);
  EXPECT_NEAR(centre_W.z(), 0.0, 1e-3);
}

// The suggestion carries what an OCU draws: the result so far (the clicked camera's pose) and
// where the cart would stand, on the ground, in the arm base frame as it stands now.
TEST_F(ApproachTest, TheSuggestionSaysWhereTheRobotWouldStand) {
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request({1.45, 0.0, 0.18}, false, false), &events);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << Said(events);
  const v1::DesignateEvent* event = Find(events, v1::APPROACH);
  ASSERT_NE(event, nullptr) << Said(events);
  ASSERT_TRUE(event->has_result());
  EXPECT_TRUE(event->result().has_camera_pose());
  EXPECT_TRUE(event->result().has_refined_poi());
  const v1::Approach& approach = event->approach();
  ASSERT_EQ(approach.outline_size(), 4);  // the rig's footprint is a rectangle.
  ASSERT_EQ(approach.route_size(), 2 + approach.via_size());
  const Eigen::VectorXd q = testing::JointsOf(*model_, testing::StateOf(*gateway_));
  const Eigen::Isometry3d X_WB = model_->CalcLinkPose(*model_->FindLink("arm_base_link"), q);
  const auto world = [&](const v1::Point& p) {
    return X_WB * Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  for (const v1::Point& corner : approach.outline()) {
    const Eigen::Vector3d p_W = world(corner);
    EXPECT_NEAR(p_W.z(), 0.0, 1e-6) << "a corner off the ground";
    centre_W += p_W / 4;
  }
  // The footprint is centred on the base link: the outline's centre is the goal; the route runs
  // from where the cart stands (the world's origin: it has not moved) to the goal.
  EXPECT_NEAR(centre_W.x(), approach.goal().x(), 1e-6);
  EXPECT_NEAR(centre_W.y(), approach.goal().y(), 1e-6);
  EXPECT_NEAR(world(approach.route(0)).head<2>().norm(), 0.0, 1e-6);
  const Eigen::Vector3d end_W = world(approach.route(approach.route_size() - 1));
  EXPECT_NEAR(end_W.x(), approach.goal().x(), 1e-6);
  EXPECT_NEAR(end_W.y(), approach.goal().y(), 1e-6);
}

// The reach view of the mast camera: after a look at the red box, its cell is reachable now; the
// ball's lies beyond the arm but within a drive, as does the far ground.
TEST_F(ApproachTest, TheReachViewShadesWhatTheArmReachesNowAndAfterAnApproach) {
  const v1::DesignateRequest box = Request({1.05, 0.35, 0.12}, false, false);
  std::vector<v1::DesignateEvent> events;
  ASSERT_TRUE(Designate(box, &events).ok()) << Said(events);
  grpc::ClientContext context;
  v1::GetReachViewRequest request;
  request.set_camera_id("mast_camera");
  request.set_columns(64);
  request.set_rows(48);
  v1::ReachView view;
  ASSERT_TRUE(stub_->GetReachView(&context, request, &view).ok());
  ASSERT_EQ(view.cells_size(), 64 * 48);
  const auto cell = [&](const v1::Pixel& px) {
    const int c = static_cast<int>(px.u() * view.columns() / view.width());
    const int r = static_cast<int>(px.v() * view.rows() / view.height());
    return view.cells(r * view.columns() + c);
  };
  EXPECT_GT(view.cells_on_map(), 0u);
  EXPECT_GT(view.reachable_now(), 0u);
  EXPECT_GT(view.after_approach(), 0u);
  EXPECT_EQ(v1::Reach_Name(cell(box.pixel())), "REACH_NOW");
  const v1::DesignateRequest ball = Request({1.45, 0.0, 0.18}, false, false);
  EXPECT_EQ(v1::Reach_Name(cell(ball.pixel())), "REACH_AFTER_APPROACH");
  EXPECT_EQ(view.cells(0), v1::REACH_AFTER_APPROACH) << "the far ground, a drive away";
}

// The canister lies behind the red box, and the way round the box to the left passes ground
// beside the cart that the lidar has not seen: the sensor looks there, the ground it cannot see
// from here at all (its tilt limit's blind zone) counts as seen, and the arm reaches the canister.
TEST_F(ApproachTest, TheCanisterBehindTheRedBoxIsReachedAfterALookAtTheWayRound) {
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request({1.6, 0.55, 0.12}, true, true), &events);
  ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << Said(events);
  EXPECT_THAT(Said(events), HasSubstr("looked at the unseen ground along the way"));
  const v1::DesignateResult& result = events.back().result();
  EXPECT_TRUE(result.approach().driven());
  const Eigen::Vector3d goal(result.goal_pose().position().x(), result.goal_pose().position().y(),
                             result.goal_pose().position().z());
  EXPECT_LT((testing::ToolPosition(*gateway_, *model_) - goal).norm(), 0.01);
  // The cart went round the box, not onto it: its footprint's inscribed circle clears the box.
  EXPECT_GT(std::hypot(Base().pose().x() - 1.05, Base().pose().y() - 0.35), 0.36 + 0.1);
}

// With no blind zone allowed, the ground beside the cart the lidar cannot see stays unknown: the
// same click is refused, and nothing moves.
TEST_F(ApproachTest, WithoutABlindZoneTheUnseenWayRoundIsRefused) {
  Start("", 0.0, "approach: {blind_zone_m: 0}");
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request({1.6, 0.55, 0.12}, true, true), &events);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
      << status.error_message() << "\n"
      << Said(events);
  EXPECT_THAT(status.error_message(), HasSubstr("no free approach"));
  EXPECT_EQ(Base().pose().x(), 0.0);
  EXPECT_EQ(Base().pose().y(), 0.0);
}

// Stop from any client during the drive halts the base within one control period (20 ms at
// 0.5 m/s: 1 cm); cancelling the designating call does too (the watchdog of a lost client).
TEST_F(ApproachTest, StopAndALostClientStopTheBaseDuringTheDrive) {
  for (const bool by_stop : {true, false}) {
    SCOPED_TRACE(by_stop ? "Stop" : "cancelled call");
    Start("", 1.0);  // real time: the drive lasts seconds.
    const v1::DesignateRequest request = Request({1.45, 0.0, 0.18}, true, true);
    grpc::ClientContext context;
    grpc::Status status;
    std::thread designation([&] {
      auto reader = stub_->Designate(&context, request);
      v1::DesignateEvent event;
      while (reader->Read(&event)) {
      }
      status = reader->Finish();
    });
    ASSERT_TRUE(testing::WaitFor([&] { return Base().moving(); })) << "the base never started";
    // Under way: a few centimetres driven.
    ASSERT_TRUE(testing::WaitFor([&] { return Base().pose().x() > 0.02; }));
    if (by_stop) {
      grpc::ClientContext stop_context;
      v1::StopRequest stop;
      stop.set_client_id("ocu-2");
      v1::StopResponse stopped;
      ASSERT_TRUE(stub_->Stop(&stop_context, stop, &stopped).ok());
    } else {
      context.TryCancel();
    }
    const v1::BaseState at_stop = Base();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const v1::BaseState later = Base();
    EXPECT_FALSE(later.moving());
    EXPECT_LT(
        std::hypot(later.pose().x() - at_stop.pose().x(), later.pose().y() - at_stop.pose().y()),
        0.011);
    EXPECT_GT(later.pose().x(), 0.0);  // it had started.
    designation.join();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
    EXPECT_EQ(absl::StrContains(status.error_message(), "(by a Stop)"), by_stop)
        << status.error_message();
  }
}

// The map lives in the odometry frame: what was scanned before a drive is where it was after it.
TEST_F(ApproachTest, TheMapKeepsItsScansInPlaceThroughADrive) {
  std::vector<v1::DesignateEvent> events;
  ASSERT_TRUE(Designate(Request({1.05, 0.35, 0.12}, false, false), &events).ok()) << Said(events);
  grpc::ClientContext description_context;
  v1::RobotDescription before;
  ASSERT_TRUE(gateway_->GetRobotDescription(&description_context, {}, &before).ok());
  {
    grpc::ClientContext context;
    v1::DriveBaseRequest drive;
    drive.mutable_goal()->set_x(0.25);
    drive.mutable_goal()->set_y(-0.1);
    drive.mutable_goal()->set_yaw(-0.3);
    auto reader = gateway_->DriveBase(&context, drive);
    v1::BaseProgress progress;
    bool done = false;
    while (reader->Read(&progress)) done = progress.done();
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_TRUE(done);
  }
  grpc::ClientContext after_context;
  v1::RobotDescription after;
  ASSERT_TRUE(gateway_->GetRobotDescription(&after_context, {}, &after).ok());
  EXPECT_EQ(after.content_hash(), before.content_hash());  // else perception would start anew.
  // Straight down onto the red box's top from above it, in the odometry frame.
  grpc::ClientContext cast_context;
  v1::CastRayRequest cast;
  cast.mutable_ray()->mutable_header()->set_frame_id("odom");
  wire::ToProto(Eigen::Vector3d(1.05, 0.35, 1.0), cast.mutable_ray()->mutable_origin());
  wire::ToProto(Eigen::Vector3d(0, 0, -1), cast.mutable_ray()->mutable_direction());
  cast.set_mode(v1::CastRayRequest::PAPER);
  v1::CastRayResponse hit;
  ASSERT_TRUE(perception_->CastRay(&cast_context, cast, &hit).ok());
  ASSERT_TRUE(hit.found()) << hit.message();
  EXPECT_EQ(hit.frame_id(), "odom");
  EXPECT_NEAR(hit.poi().z(), 0.12, 0.03);
  // And a designation of the box from the new pose finds it where it truly is.
  model_ = testing::DescribedModel(*gateway_);
  const testing::Click click = testing::ClickOn(*gateway_, *model_, {1.05, 0.35, 0.12});
  v1::DesignateRequest request = Request({1.05, 0.35, 0.12}, false, false);
  events.clear();
  ASSERT_TRUE(Designate(request, &events).ok()) << Said(events);
  const v1::DesignateResult& result = events.back().result();
  const Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                                result.refined_poi().point().z());
  EXPECT_LT((refined - click.truth_B).norm(), 0.02) << refined.transpose();
}

// A click on a frame captured before the base drove (an OCU sends the stamp of the frame it
// shows): the ray is the one the camera saw then, from where the robot stood then, so the POI is
// the clicked box, not whatever the old pixel shows from where the camera is now.
TEST_F(ApproachTest, AClickOnAFrameFromBeforeADriveDesignatesWhatThatFrameShowed) {
  const Eigen::Vector3d box_top_W(1.05, 0.35, 0.12);
  const v1::DesignateRequest old_click = [&] {
    v1::DesignateRequest request = Request(box_top_W, false, false);
    grpc::ClientContext context;
    v1::GetFrameRequest get;
    get.set_camera_id("mast_camera");
    v1::Frame frame;
    EXPECT_TRUE(stub_->GetFrame(&context, get, &frame).ok());
    request.set_frame_stamp_ns(frame.stamp_ns());
    return request;
  }();
  {
    grpc::ClientContext context;
    v1::DriveBaseRequest drive;
    drive.mutable_goal()->set_x(0.2);
    drive.mutable_goal()->set_y(0.1);
    drive.mutable_goal()->set_yaw(0.25);
    auto reader = gateway_->DriveBase(&context, drive);
    v1::BaseProgress progress;
    while (reader->Read(&progress)) {
    }
    ASSERT_TRUE(reader->Finish().ok());
  }
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(old_click, &events);
  ASSERT_FALSE(events.empty()) << status.error_message();
  ASSERT_EQ(events.front().stage(), v1::RAY);
  // The box's top in the arm base frame as the cart stands now lies on the designated ray.
  const Eigen::VectorXd q = testing::JointsOf(*model_, testing::StateOf(*gateway_));
  const Eigen::Isometry3d X_BW =
      model_->CalcLinkPose(*model_->FindLink("arm_base_link"), q).inverse();
  const Eigen::Vector3d box_B = X_BW * box_top_W;
  const v1::Ray& ray = events.front().ray();
  const Eigen::Vector3d origin(ray.origin().x(), ray.origin().y(), ray.origin().z());
  const Eigen::Vector3d along =
      Eigen::Vector3d(ray.direction().x(), ray.direction().y(), ray.direction().z()).normalized();
  const Eigen::Vector3d off = (box_B - origin) - (box_B - origin).dot(along) * along;
  EXPECT_LT(off.norm(), 0.005) << "the ray passes " << off.norm() << " m from the box's top\n"
                               << Said(events);
  // And where REFINE answers, its POI is the box's top.
  const v1::DesignateEvent* refine = Find(events, v1::REFINE);
  if (refine != nullptr && refine->has_point()) {
    const Eigen::Vector3d poi(refine->point().point().x(), refine->point().point().y(),
                              refine->point().point().z());
    EXPECT_LT((poi - box_B).norm(), 0.03) << poi.transpose() << "\n" << Said(events);
  }
}

// A wall across the way: the approach is refused FAILED_PRECONDITION naming where the obstacle
// is, and nothing moves.
TEST_F(ApproachTest, AnApproachBlockedInTheMapIsRefusedNamingThePlace) {
  // A low wall across the cart's way (the camera and the lidar look over it), the ball behind.
  const std::string scene = ::testing::TempDir() + "ball_behind_a_wall.yaml";
  std::ofstream(scene)
      << "name: ball_behind_a_wall\n"
         "ground: {height: 0.0, color: [118, 112, 98], checker_m: 0.5}\n"
         "light: {direction: [0.3, 0.2, -1.0], ambient: 0.4}\n"
         "objects:\n"
         "  - {name: wall, shape: box, size: [0.1, 3.0, 0.3], position: [1.05, 0, 0.15],"
         " color: [150, 100, 60]}\n"
         "  - {name: ball, shape: sphere, radius: 0.09, position: [1.6, 0.0, 0.09],"
         " color: [40, 170, 60]}\n";
  Start("scene: " + scene);
  std::vector<v1::DesignateEvent> events;
  const v1::RobotState before = testing::StateOf(*gateway_);
  const grpc::Status status = Designate(Request({1.6, 0.0, 0.18}, true, true), &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
      << status.error_message() << "\n"
      << Said(events);
  EXPECT_THAT(status.error_message(), HasSubstr("an obstacle in the map at ("));
  EXPECT_THAT(status.error_message(), HasSubstr(") m in odom"));
  const v1::RobotState after = testing::StateOf(*gateway_);
  for (int i = 0; i < before.joints().name_size(); ++i) {
    const std::string& joint = before.joints().name(i);
    if (joint.starts_with("arm_") || joint.starts_with("base_")) {
      EXPECT_EQ(after.joints().position(i), before.joints().position(i)) << joint;
    }
  }
}

// No base in the rig description: an object out of reach ends OUT_OF_RANGE as before, with no
// APPROACH and no suggestion.
TEST_F(ApproachTest, WithoutABaseAnObjectOutOfReachIsOutOfRangeWithNoSuggestion) {
  Start("base: null");
  grpc::ClientContext context;
  v1::RobotDescription description;
  ASSERT_TRUE(gateway_->GetRobotDescription(&context, {}, &description).ok());
  EXPECT_FALSE(description.has_base());
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request({1.45, 0.0, 0.18}, true, true), &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE) << status.error_message();
  EXPECT_THAT(status.error_message(), ::testing::Not(HasSubstr("APPROACH")));
  for (const auto& e : events) EXPECT_NE(e.stage(), v1::APPROACH) << e.message();
  // Nothing is shaded as reachable after an approach.
  grpc::ClientContext view_context;
  v1::ReachView view;
  ASSERT_TRUE(stub_->GetReachView(&view_context, {}, &view).ok());
  EXPECT_EQ(view.after_approach(), 0u);
  EXPECT_GT(view.reachable_now(), 0u);
}

}  // namespace
}  // namespace designate
