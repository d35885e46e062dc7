// The kinematics service's implemented RPCs over a real in-process server.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "designate/v1/kinematics.grpc.pb.h"
#include "services/chassis/server.h"
#include "services/kinematics/build.h"
#include "tests/kinematics/planar_arm.h"
#include "tests/kinematics/serial_urdf.h"
#include "tests/support/shared_data.h"

namespace designate {
namespace {

using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class KinematicsServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<chassis::NamedService> services;
    services.push_back(*kinematics_service::BuildKinematicsService(YAML::Node()));
    server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    stub_ = v1::Kinematics::NewStub(server_->InProcessChannel());
  }

  grpc::Status Load(const std::string& urdf, const std::string& base, const std::string& tip,
                    v1::LoadRobotResponse* response) {
    v1::LoadRobotRequest request;
    request.set_urdf(urdf);
    request.set_base_link(base);
    request.set_tip_link(tip);
    grpc::ClientContext context;
    return stub_->LoadRobot(&context, request, response);
  }

  grpc::Status Workspace(v1::Workspace* response) {
    grpc::ClientContext context;
    return stub_->GetWorkspace(&context, v1::GetWorkspaceRequest(), response);
  }

  std::string Jaco() const {
    return testing::ReadFile(testing::SharedRobot("kinova_jaco_j2n6s300.urdf"));
  }

  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Kinematics::Stub> stub_;
};

TEST_F(KinematicsServiceTest, WorkspaceBeforeAnyRobotIsFailedPrecondition) {
  v1::Workspace workspace;
  grpc::Status status = Workspace(&workspace);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("LoadRobot"));
}

TEST_F(KinematicsServiceTest, LoadsTheJacoAndReportsItsWorkspace) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  v1::LoadRobotResponse response;
  grpc::Status status = Load(Jaco(), "j2n6s300_link_base", "j2n6s300_end_effector", &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.robot_name(), "j2n6s300");
  EXPECT_EQ(response.link_count(), 16u);
  EXPECT_THAT(response.ik_method(), HasSubstr("closed form: joints 4, 5 meeting"));
  EXPECT_THAT(response.joint_names(),
              ElementsAre("j2n6s300_joint_1", "j2n6s300_joint_2", "j2n6s300_joint_3",
                          "j2n6s300_joint_4", "j2n6s300_joint_5", "j2n6s300_joint_6"));
  v1::Workspace workspace;
  ASSERT_TRUE(Workspace(&workspace).ok());
  EXPECT_EQ(workspace.frame_id(), "j2n6s300_link_base");
  EXPECT_NEAR(workspace.sphere().center().z(), 0.15675, 1e-12);
  EXPECT_NEAR(workspace.sphere().radius(), 1.0445, 1e-4);
  EXPECT_EQ(workspace.lowest_joint(), "j2n6s300_joint_1");
  // The padded geometry reaches past the tip's reach (the hand and the links' girth), not far.
  EXPECT_GT(workspace.collision_radius_m(), workspace.sphere().radius());
  EXPECT_LT(workspace.collision_radius_m(), workspace.sphere().radius() + 0.5);
}

TEST_F(KinematicsServiceTest, BadRequestsAreInvalidArgumentsAndKeepTheLoadedRobot) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  v1::LoadRobotResponse response;
  ASSERT_TRUE(Load(Jaco(), "j2n6s300_link_base", "j2n6s300_end_effector", &response).ok());
  struct Case {
    std::string urdf, base, tip, reason;
  };
  const std::vector<Case> cases = {
      {"<robot", "", "tip", "not well-formed XML"},
      {Jaco(), "", "", "tip_link is empty"},
      {Jaco(), "nowhere", "j2n6s300_end_effector", "base link 'nowhere'"},
      {Jaco(), "j2n6s300_link_base", "gripper", "tip link 'gripper'"},
      {Jaco(), "j2n6s300_link_6", "j2n6s300_link_base", "is not below base link"},
      {Jaco(), "j2n6s300_link_6", "j2n6s300_end_effector", "no movable joint"},
  };
  for (const Case& c : cases) {
    grpc::Status status = Load(c.urdf, c.base, c.tip, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.reason;
    EXPECT_THAT(status.error_message(), HasSubstr(c.reason));
  }
  v1::Workspace workspace;
  ASSERT_TRUE(Workspace(&workspace).ok());
  EXPECT_EQ(workspace.frame_id(), "j2n6s300_link_base");  // still the Jaco loaded first.
}

// A request over a limit is RESOURCE_EXHAUSTED naming it, and the arm loaded before stays. The
// nesting overflowed the service's stack while parsing; the long chain took seconds a request.
TEST_F(KinematicsServiceTest, RequestsOverTheLimitsAreResourceExhaustedAndKeepTheLoadedRobot) {
  v1::LoadRobotResponse response;
  ASSERT_TRUE(Load(testing::kPlanarArm, "base", "tool", &response).ok());
  std::string deep = "<robot name=\"r\"><link name=\"a\"><visual>";
  for (int i = 0; i < 100'000; ++i) deep += "<x>";
  std::vector<testing::SerialJoint> joints(65,
                                           {Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitZ()});
  for (size_t i = 0; i < joints.size(); i += 2) joints[i].axis = Eigen::Vector3d::UnitY();
  struct Case {
    std::string urdf, tip, reason;
  };
  const std::vector<Case> cases = {
      {deep, "a", "element nesting depth 33 is over the limit of 32"},
      {testing::SerialUrdf(joints), "tool", "65 movable joints, over the limit of 64"},
  };
  for (const Case& c : cases) {
    grpc::Status status = Load(c.urdf, "", c.tip, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << c.reason;
    EXPECT_THAT(status.error_message(), HasSubstr(c.reason));
  }
  v1::Workspace workspace;
  ASSERT_TRUE(Workspace(&workspace).ok());
  EXPECT_EQ(workspace.frame_id(), "base");  // still the planar arm.
  joints.resize(64);
  EXPECT_TRUE(Load(testing::SerialUrdf(joints), "", "tool", &response).ok());
  EXPECT_EQ(response.joint_names_size(), 64);
}

TEST_F(KinematicsServiceTest, GoalPoseFollowsTheEndEffectorsPitchMethod) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  v1::LoadRobotRequest load;
  load.set_urdf(Jaco());
  load.set_base_link("j2n6s300_link_base");
  load.set_tip_link("j2n6s300_end_effector");
  load.mutable_end_effector()->set_pitch_method(v1::EndEffectorDescription::AIMING_POINT);
  load.mutable_end_effector()->set_pitch_value(1.0);  // aiming point 1 m up the base Z axis.
  v1::LoadRobotResponse loaded;
  grpc::ClientContext load_context;
  ASSERT_TRUE(stub_->LoadRobot(&load_context, load, &loaded).ok());
  v1::ComputeGoalPoseRequest request;
  request.mutable_poi()->set_x(1.0);
  request.set_standoff_m(0.1);
  v1::ComputeGoalPoseResponse response;
  grpc::ClientContext context;
  ASSERT_TRUE(stub_->ComputeGoalPose(&context, request, &response).ok());
  // Z_E = normalize((1, 0, -1)): 45 deg down, the tool backed off 0.1 m along it.
  EXPECT_NEAR(response.pitch(), std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(response.goal().position().x(), 1.0 - 0.1 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(response.goal().position().z(), 0.1 * std::sqrt(0.5), 1e-12);
}

TEST_F(KinematicsServiceTest, GoalPoseErrors) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  v1::ComputeGoalPoseRequest request;
  request.mutable_poi()->set_x(1.0);
  v1::ComputeGoalPoseResponse response;
  {
    grpc::ClientContext context;
    EXPECT_EQ(stub_->ComputeGoalPose(&context, request, &response).error_code(),
              grpc::StatusCode::FAILED_PRECONDITION);
  }
  v1::LoadRobotResponse loaded;
  ASSERT_TRUE(Load(Jaco(), "j2n6s300_link_base", "j2n6s300_end_effector", &loaded).ok());
  request.mutable_poi()->set_y(NAN);
  grpc::ClientContext nan_context;
  grpc::Status nan = stub_->ComputeGoalPose(&nan_context, request, &response);
  EXPECT_EQ(nan.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(nan.error_message(), HasSubstr("poi"));
  request.mutable_poi()->set_x(0);
  request.mutable_poi()->set_y(0);
  request.mutable_poi()->set_z(0.5);
  grpc::ClientContext axis_context;
  EXPECT_EQ(stub_->ComputeGoalPose(&axis_context, request, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

class SolveIkServiceTest : public KinematicsServiceTest {
 protected:
  void SetUp() override {
    KinematicsServiceTest::SetUp();
    DESIGNATE_SKIP_WITHOUT_SHARED("robots");
    v1::LoadRobotRequest load;
    load.set_urdf(Jaco());
    load.set_base_link("j2n6s300_link_base");
    load.set_tip_link("j2n6s300_end_effector");
    load.mutable_end_effector()->set_pitch_method(v1::EndEffectorDescription::AIMING_POINT);
    load.mutable_end_effector()->set_pitch_value(0.5);  // reach down from 0.5 m up the base axis.
    v1::LoadRobotResponse loaded;
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->LoadRobot(&context, load, &loaded).ok());
    for (const std::string& name : loaded.joint_names()) {
      current_.add_name(name);
      current_.add_position(1.0);
    }
    current_.add_name("ptu_pan");  // joints outside the arm are ignored.
    current_.add_position(0.3);
  }
  grpc::Status Solve(const v1::SolveIkRequest& request, v1::SolveIkResponse* response,
                     std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    return stub_->SolveIk(&context, request, response);
  }
  v1::JointState current_;
};

TEST_F(SolveIkServiceTest, SolvesAPoiAndOrdersSolutionsByDistance) {
  v1::SolveIkRequest request;
  request.mutable_poi()->set_x(0.5);
  request.mutable_poi()->set_y(0.2);
  request.mutable_poi()->set_z(0.1);
  *request.mutable_current() = current_;
  v1::SolveIkResponse response;
  grpc::Status status = Solve(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_code() << ": " << status.error_message();
  ASSERT_GT(response.solutions_size(), 0);
  EXPECT_THAT(response.mode_used(), ::testing::AnyOf("6D", "5D"));
  ASSERT_EQ(response.distances_size(), response.solutions_size());
  for (int i = 1; i < response.distances_size(); ++i) {
    EXPECT_GE(response.distances(i), response.distances(i - 1));
  }
  EXPECT_EQ(response.solutions(0).name_size(), 6);
  EXPECT_EQ(response.solutions(0).name(0), "j2n6s300_joint_1");
}

TEST_F(SolveIkServiceTest, ErrorsNameTheCause) {
  v1::SolveIkResponse response;
  v1::SolveIkRequest no_target;
  *no_target.mutable_current() = current_;
  EXPECT_EQ(Solve(no_target, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::SolveIkRequest missing_joint;
  missing_joint.mutable_poi()->set_x(0.4);
  missing_joint.mutable_current()->add_name("j2n6s300_joint_1");
  missing_joint.mutable_current()->add_position(0.0);
  grpc::Status missing = Solve(missing_joint, &response);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(missing.error_message(), HasSubstr("j2n6s300_joint_2"));

  v1::SolveIkRequest nan_joint;
  nan_joint.mutable_poi()->set_x(0.4);
  *nan_joint.mutable_current() = current_;
  nan_joint.mutable_current()->set_position(2, NAN);
  EXPECT_EQ(Solve(nan_joint, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::SolveIkRequest bad_quaternion;
  bad_quaternion.mutable_pose()->mutable_orientation()->set_x(0.5);
  *bad_quaternion.mutable_current() = current_;
  grpc::Status quaternion = Solve(bad_quaternion, &response);
  EXPECT_EQ(quaternion.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(quaternion.error_message(), HasSubstr("unit quaternion"));

  v1::SolveIkRequest far;
  far.mutable_poi()->set_x(3.0);  // three times the Jaco's reach.
  *far.mutable_current() = current_;
  grpc::Status unreachable = Solve(far, &response);
  EXPECT_EQ(unreachable.error_code(), grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_THAT(unreachable.error_message(), HasSubstr("closest attempt was"));

  grpc::Status late = Solve(far, &response, std::chrono::milliseconds(1));
  EXPECT_EQ(late.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
}

class PathServiceTest : public KinematicsServiceTest {
 protected:
  void SetUp() override {
    KinematicsServiceTest::SetUp();
    v1::LoadRobotResponse loaded;
    ASSERT_TRUE(Load(testing::kPlanarArm, "base", "tool", &loaded).ok());
    for (const Eigen::Vector3d& c : testing::Wall().voxel_centers_B) {
      v1::Point* point = wall_.add_centers();
      point->set_x(c.x());
      point->set_y(c.y());
      point->set_z(c.z());
    }
    wall_.set_resolution_m(0.05);
    wall_.set_frame_id("base");
  }
  static v1::JointState Joints(double a, double b, double c) {
    v1::JointState state;
    for (const char* name : {"j1", "j2", "j3"}) state.add_name(name);
    for (double value : {a, b, c}) state.add_position(value);
    return state;
  }
  v1::PlanPathRequest Request(const v1::JointState& start, const v1::JointState& goal) const {
    v1::PlanPathRequest request;
    *request.mutable_start() = start;
    *request.mutable_goal() = goal;
    *request.mutable_voxels() = wall_;
    return request;
  }
  grpc::Status Plan(const v1::PlanPathRequest& request, v1::PlanPathResponse* response,
                    std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    return stub_->PlanPath(&context, request, response);
  }
  grpc::Status Check(const v1::JointTrajectory& trajectory, v1::CheckPathResponse* response) {
    v1::CheckPathRequest request;
    *request.mutable_trajectory() = trajectory;
    *request.mutable_voxels() = wall_;
    grpc::ClientContext context;
    return stub_->CheckPath(&context, request, response);
  }
  v1::VoxelSet wall_;
};

TEST_F(PathServiceTest, PlansAroundTheWallAndThePathChecksValid) {
  v1::PlanPathResponse response;
  grpc::Status status = Plan(Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0)), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::EXACT);
  const v1::JointTrajectory& trajectory = response.trajectory();
  ASSERT_GE(trajectory.points_size(), 2);
  EXPECT_THAT(trajectory.joint_names(), ElementsAre("j1", "j2", "j3"));
  EXPECT_NEAR(trajectory.points(0).positions(0), -1.2, 1e-12);
  EXPECT_NEAR(trajectory.points(trajectory.points_size() - 1).positions(0), 1.2, 1e-12);
  for (int i = 1; i < trajectory.points_size(); ++i) {
    EXPECT_GT(trajectory.points(i).time_from_start_ns(),
              trajectory.points(i - 1).time_from_start_ns());
  }
  v1::CheckPathResponse check;
  ASSERT_TRUE(Check(trajectory, &check).ok());
  EXPECT_TRUE(check.valid());
  EXPECT_EQ(check.first_invalid_point(), -1);
}

// stop_at_corners rests the arm at every corner of its path (the path around the wall has at
// least one), moving in a straight line in joint space from each rest to the next; by default the
// arm passes corners on checked blends. Either way the trajectory starts and ends at rest, every
// point carries its velocities, and CheckPath finds it valid.
TEST_F(PathServiceTest, CornersAreBlendedUnlessTheRequestStopsAtThem) {
  for (const bool stop : {false, true}) {
    SCOPED_TRACE(stop ? "stop_at_corners" : "blended");
    v1::PlanPathRequest request = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
    request.set_stop_at_corners(stop);
    v1::PlanPathResponse response;
    ASSERT_TRUE(Plan(request, &response).ok());
    ASSERT_EQ(response.outcome(), v1::PlanPathResponse::EXACT) << response.message();
    const v1::JointTrajectory& trajectory = response.trajectory();
    ASSERT_GE(trajectory.points_size(), 3);
    std::vector<Eigen::Vector3d> q, v;
    for (const v1::JointTrajectoryPoint& point : trajectory.points()) {
      ASSERT_EQ(point.positions_size(), 3);
      ASSERT_EQ(point.velocities_size(), 3);
      q.emplace_back(point.positions(0), point.positions(1), point.positions(2));
      v.emplace_back(point.velocities(0), point.velocities(1), point.velocities(2));
    }
    EXPECT_EQ(v.front().norm(), 0.0);
    EXPECT_LT(v.back().norm(), 1e-9);
    std::vector<size_t> rests;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i].norm() < 1e-9) rests.push_back(i);
    }
    if (stop) {
      EXPECT_GE(rests.size(), 3u) << "no rest at a corner";
      for (size_t r = 1; r < rests.size(); ++r) {
        const Eigen::Vector3d from = q[rests[r - 1]], to = q[rests[r]];
        for (size_t i = rests[r - 1] + 1; i < rests[r]; ++i) {
          const Eigen::Vector3d off = (q[i] - from) - (q[i] - from).dot((to - from).normalized()) *
                                                          (to - from).normalized();
          EXPECT_LT(off.norm(), 1e-9) << "point " << i << " is off the straight line between rests";
        }
      }
    }
    v1::CheckPathResponse check;
    ASSERT_TRUE(Check(trajectory, &check).ok());
    EXPECT_TRUE(check.valid());
  }
}

TEST_F(PathServiceTest, CheckPathFindsTheStraightLineThroughTheWall) {
  v1::JointTrajectory straight;
  for (const char* name : {"j1", "j2", "j3"}) straight.add_joint_names(name);
  for (double j1 : {-1.2, 1.2}) {
    v1::JointTrajectoryPoint* point = straight.add_points();
    for (double value : {j1, 0.0, 0.0}) point->add_positions(value);
  }
  v1::CheckPathResponse check;
  ASSERT_TRUE(Check(straight, &check).ok());
  EXPECT_FALSE(check.valid());
  EXPECT_EQ(check.first_invalid_point(), 1);
  EXPECT_THAT(check.colliding_links(), ::testing::Contains("environment"));
}

TEST_F(PathServiceTest, StartOrGoalInCollisionIsAnOutcomeNamingTheLinks) {
  // Outcomes the caller branches on travel in the response, with no trajectory.
  v1::PlanPathResponse response;
  ASSERT_TRUE(Plan(Request(Joints(1.2, 2.9, 2.9), Joints(1.2, 0, 0)), &response).ok());
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::INVALID_START);
  EXPECT_THAT(response.message(), HasSubstr("start is not valid"));
  EXPECT_THAT(response.message(), HasSubstr("l1"));
  EXPECT_EQ(response.trajectory().points_size(), 0);
  response.Clear();
  ASSERT_TRUE(Plan(Request(Joints(1.5, 0, 0), Joints(0, 0, 0)), &response).ok());
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::INVALID_GOAL);
  EXPECT_THAT(response.message(), HasSubstr("environment"));
  EXPECT_EQ(response.trajectory().points_size(), 0);
  // The same goal inside an allowed zone around the target is accepted.
  v1::PlanPathRequest approach = Request(Joints(1.5, 0, 0), Joints(0, 0, 0));
  approach.mutable_allowed_zone_center()->set_x(0.7);
  approach.mutable_allowed_zone_center()->set_z(0.15);
  approach.set_allowed_zone_radius_m(0.25);
  grpc::Status allowed = Plan(approach, &response);
  EXPECT_TRUE(allowed.ok()) << allowed.error_message();
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::EXACT) << response.message();
}

TEST_F(PathServiceTest, ListedPairsAreNotChecked) {
  // Folding l3 back onto l1 is a self-collision, until the pair is listed as ignored.
  v1::PlanPathResponse response;
  ASSERT_TRUE(Plan(Request(Joints(1.2, 2.9, 2.9), Joints(1.2, 0, 0)), &response).ok());
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::INVALID_START);
  v1::LoadRobotRequest load;
  load.set_urdf(testing::kPlanarArm);
  load.set_tip_link("tool");
  v1::LinkPair* pair = load.add_ignored_collision_pairs();
  pair->set_link_a("l3");
  pair->set_link_b("l1");
  v1::LoadRobotResponse loaded;
  grpc::ClientContext context;
  ASSERT_TRUE(stub_->LoadRobot(&context, load, &loaded).ok());
  grpc::Status status = Plan(Request(Joints(1.2, 2.9, 2.9), Joints(1.2, 0, 0)), &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.outcome(), v1::PlanPathResponse::EXACT) << response.message();
  pair->set_link_b("ghost");
  grpc::ClientContext bad_context;
  EXPECT_EQ(stub_->LoadRobot(&bad_context, load, &loaded).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(PathServiceTest, BadRequests) {
  v1::PlanPathResponse response;
  v1::PlanPathRequest other_frame = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  other_frame.mutable_voxels()->set_frame_id("map");
  EXPECT_EQ(Plan(other_frame, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::PlanPathRequest nan_voxel = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  nan_voxel.mutable_voxels()->mutable_centers(3)->set_y(NAN);
  grpc::Status nan = Plan(nan_voxel, &response);
  EXPECT_EQ(nan.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(nan.error_message(), HasSubstr("voxels.centers[3]"));
  v1::PlanPathRequest planner = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  planner.set_planner("Dijkstra");
  EXPECT_EQ(Plan(planner, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::PlanPathRequest map = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  map.set_use_perception_map(true);
  EXPECT_EQ(Plan(map, &response).error_code(), grpc::StatusCode::UNIMPLEMENTED);
  v1::PlanPathRequest missing = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  missing.mutable_goal()->mutable_name()->RemoveLast();
  missing.mutable_goal()->mutable_position()->RemoveLast();
  grpc::Status missing_status = Plan(missing, &response);
  EXPECT_EQ(missing_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(missing_status.error_message(), HasSubstr("j3"));
}

// A wall of voxels along the +x axis from the base out beyond the arm's reach: the first link
// cannot pass angle 0, and its limits (+-3 rad) keep it from going round, so no path joins
// j1 = -1.2 to j1 = +1.2. A scene with no path makes the planner's end independent of how fast
// the machine is: only the budget or the deadline can end it.
class NoPathTest : public PathServiceTest {
 protected:
  void SetUp() override {
    PathServiceTest::SetUp();
    wall_.clear_centers();
    for (double x = 0.125; x < 1.2; x += 0.05) {
      v1::Point* point = wall_.add_centers();
      point->set_x(x);
      point->set_y(0.0);
      point->set_z(0.15);
    }
  }
};

TEST_F(NoPathTest, TheBudgetEndsTheSearchWithoutATrajectory) {
  v1::PlanPathRequest request = Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0));
  request.set_max_planning_time_s(0.3);
  v1::PlanPathResponse response;
  grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  // RRTConnect ends with its nearest miss (APPROXIMATE), another planner may have none (TIMEOUT):
  // either way no trajectory comes with it.
  EXPECT_THAT(response.outcome(),
              AnyOf(v1::PlanPathResponse::APPROXIMATE, v1::PlanPathResponse::TIMEOUT));
  EXPECT_THAT(response.message(), HasSubstr("no exact path within 0.3 s"));
  EXPECT_EQ(response.trajectory().points_size(), 0);
  EXPECT_GE(response.planning_time_s(), 0.25);
}

TEST_F(NoPathTest, TheCallsDeadlineEndsTheSearchAsDeadlineExceeded) {
  // The budget (5 s by default) is longer than the call: the deadline ends the search. Whether
  // the server's answer or the client's own timer comes first, the code is the same.
  v1::PlanPathResponse response;
  grpc::Status status = Plan(Request(Joints(-1.2, 0, 0), Joints(1.2, 0, 0)), &response,
                             std::chrono::milliseconds(300));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
}

TEST(KinematicsConfigTest, PreloadsAnArmFromTheConfigSection) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  YAML::Node document;
  document["kinematics"]["urdf_file"] = testing::SharedRobot("ur5.urdf");
  document["kinematics"]["tip_link"] = "tool0";
  EXPECT_TRUE(kinematics_service::BuildKinematicsService(document).ok());
  document["kinematics"]["tip_link"] = "nope";
  EXPECT_EQ(kinematics_service::BuildKinematicsService(document).status().code(),
            absl::StatusCode::kInvalidArgument);
  document["kinematics"]["tip"] = "tool0";
  EXPECT_THAT(std::string(kinematics_service::BuildKinematicsService(document).status().message()),
              HasSubstr("unknown key 'tip'"));
  YAML::Node missing;
  missing["kinematics"]["urdf_file"] = "/nonexistent.urdf";
  missing["kinematics"]["tip_link"] = "tool0";
  EXPECT_EQ(kinematics_service::BuildKinematicsService(missing).status().code(),
            absl::StatusCode::kNotFound);
}

TEST(KinematicsConfigTest, ARelativeUrdfFileResolvesAgainstTheConfigFilesFolder) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("kinematics_config_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "robot");
  std::ofstream(dir / "robot" / "arm.urdf") << R"(<robot name="two">
    <link name="base"/><link name="upper"/><link name="tool"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="upper"/><child link="tool"/>
      <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    </joint></robot>)";
  YAML::Node document;
  document["kinematics"]["urdf_file"] = "robot/arm.urdf";
  document["kinematics"]["tip_link"] = "tool";
  EXPECT_TRUE(kinematics_service::BuildKinematicsService(document, dir.string()).ok());
  EXPECT_EQ(kinematics_service::BuildKinematicsService(document, "/nonexistent").status().code(),
            absl::StatusCode::kNotFound);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace designate
