// The hardware gateway's RPCs over a real in-process server on the built-in simulated rig.
#include "services/hardware_gateway/gateway_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "libs/robot_model/urdf_parser.h"
#include "services/chassis/server.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

class GatewayServiceTest : public ::testing::Test {
 protected:
  // `extra`: more keys of the hardware_gateway section, e.g. ", variant: rgbd_ptu".
  void StartServer(double time_scale, const std::string& extra = "") {
    chassis::ChassisConfig config;
    config.document =
        YAML::Load("hardware_gateway: {time_scale: " + std::to_string(time_scale) + extra + "}");
    std::vector<chassis::NamedService> services;
    absl::StatusOr<chassis::NamedService> gateway =
        gateway_service::BuildHardwareGatewayService(config);
    ASSERT_TRUE(gateway.ok()) << gateway.status();
    services.push_back(*std::move(gateway));
    server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    stub_ = v1::HardwareGateway::NewStub(server_->InProcessChannel());
  }
  void SetUp() override { StartServer(0.0); }

  v1::RobotState State() {
    grpc::ClientContext context;
    v1::RobotState state;
    EXPECT_TRUE(stub_->GetRobotState(&context, {}, &state).ok());
    return state;
  }
  double Joint(const std::string& name) {
    const v1::RobotState state = State();
    for (int i = 0; i < state.joints().name_size(); ++i) {
      if (state.joints().name(i) == name) return state.joints().position(i);
    }
    ADD_FAILURE() << "no joint " << name;
    return NAN;
  }
  // Moves arm_joint_2 by `delta` over `seconds` (well within its 0.628 rad/s limit when slow).
  v1::ExecuteTrajectoryRequest Move(double delta, double seconds) {
    v1::ExecuteTrajectoryRequest request;
    v1::JointTrajectory* t = request.mutable_trajectory();
    t->add_joint_names("arm_joint_2");
    const double start = Joint("arm_joint_2");
    for (int i = 1; i <= 5; ++i) {
      v1::JointTrajectoryPoint* p = t->add_points();
      p->add_positions(start + delta * i / 5);
      p->set_time_from_start_ns(static_cast<int64_t>(seconds * 1e9 * i / 5));
    }
    return request;
  }
  grpc::Status Execute(const v1::ExecuteTrajectoryRequest& request,
                       std::vector<v1::TrajectoryProgress>* out = nullptr) {
    grpc::ClientContext context;
    auto reader = stub_->ExecuteTrajectory(&context, request);
    v1::TrajectoryProgress progress;
    while (reader->Read(&progress)) {
      if (out) out->push_back(progress);
    }
    return reader->Finish();
  }
  grpc::Status Scan(const v1::ScanRequest& request, std::vector<v1::ScanChunk>* out = nullptr) {
    grpc::ClientContext context;
    auto reader = stub_->Scan(&context, request);
    v1::ScanChunk chunk;
    while (reader->Read(&chunk)) {
      if (out) out->push_back(chunk);
    }
    return reader->Finish();
  }
  grpc::Status Aim(const v1::AimRequest& request, v1::AimResponse* response) {
    grpc::ClientContext context;
    return stub_->Aim(&context, request, response);
  }

  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::HardwareGateway::Stub> stub_;
};

TEST_F(GatewayServiceTest, DescribesTheRobotItsDevicesAndTheGroundInTheArmBaseFrame) {
  grpc::ClientContext context;
  v1::RobotDescription d;
  ASSERT_TRUE(stub_->GetRobotDescription(&context, {}, &d).ok());
  EXPECT_THAT(d.urdf(), HasSubstr("<robot name=\"eod_rig\">"));
  EXPECT_EQ(d.arm_base_link(), "arm_base_link");
  EXPECT_EQ(d.arm_joint_names_size(), 6);
  EXPECT_EQ(d.ptu_joint_names_size(), 2);
  EXPECT_EQ(d.devices_size(), 7);  // PTU, arm, base, lidar, three cameras.
  EXPECT_EQ(d.end_effector().pitch_method(), v1::EndEffectorDescription::AIMING_POINT);
  // The cart: the URDF's root is its odometry frame, with the planar joints down to base_link.
  ASSERT_TRUE(d.has_base());
  EXPECT_EQ(d.base().odom_frame(), "odom");
  EXPECT_EQ(d.base().base_link(), "base_link");
  EXPECT_THAT(
      std::vector<std::string>(d.base().joint_names().begin(), d.base().joint_names().end()),
      ::testing::ElementsAre("base_x", "base_y", "base_yaw"));
  EXPECT_EQ(d.base().footprint_size(), 4);
  EXPECT_THAT(d.urdf(), HasSubstr("<link name=\"odom\"/>"));
  EXPECT_NEAR(d.ground_point().z(), -0.35, 1e-12);  // the arm base sits on the cart's top.
  EXPECT_NEAR(d.ground_normal().z(), 1.0, 1e-12);
}

TEST_F(GatewayServiceTest, CamerasTheirCalibrationAndFrames) {
  grpc::ClientContext list_context;
  v1::ListCamerasResponse cameras;
  ASSERT_TRUE(stub_->ListCameras(&list_context, {}, &cameras).ok());
  ASSERT_EQ(cameras.cameras_size(), 3);
  EXPECT_EQ(cameras.cameras(0).id(), "mast_camera");
  EXPECT_EQ(cameras.cameras(0).width(), 1280u);

  grpc::ClientContext info_context;
  v1::GetCameraInfoRequest info_request;
  info_request.set_camera_id("chassis_camera");
  v1::CameraInfo info;
  ASSERT_TRUE(stub_->GetCameraInfo(&info_context, info_request, &info).ok());
  EXPECT_EQ(info.header().frame_id(), "chassis_camera_optical_frame");
  EXPECT_EQ(info.distortion_model(), "plumb_bob");
  EXPECT_EQ(info.k(0), 700.0);
  EXPECT_EQ(info.p_size(), 12);

  grpc::ClientContext frame_context;
  v1::Frame frame;
  ASSERT_TRUE(stub_->GetFrame(&frame_context, {}, &frame).ok());
  EXPECT_EQ(frame.camera_id(), "mast_camera");
  EXPECT_EQ(frame.width(), 1280u);
  EXPECT_EQ(frame.height(), 720u);
  EXPECT_GT(frame.stamp_ns(), 0);
  ASSERT_GT(frame.jpeg().size(), 1000u);
  EXPECT_EQ(static_cast<uint8_t>(frame.jpeg()[0]), 0xFF);

  for (const char* rpc : {"GetCameraInfo", "GetFrame", "StreamFrames"}) {
    grpc::ClientContext context;
    grpc::Status status;
    if (std::string(rpc) == "GetCameraInfo") {
      v1::GetCameraInfoRequest r;
      r.set_camera_id("nose_camera");
      status = stub_->GetCameraInfo(&context, r, &info);
    } else if (std::string(rpc) == "GetFrame") {
      v1::GetFrameRequest r;
      r.set_camera_id("nose_camera");
      status = stub_->GetFrame(&context, r, &frame);
    } else {
      v1::StreamFramesRequest r;
      r.set_camera_id("nose_camera");
      status = stub_->StreamFrames(&context, r)->Finish();
    }
    EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << rpc;
    EXPECT_THAT(status.error_message(), HasSubstr("unknown camera 'nose_camera'")) << rpc;
  }
}

// A slow frame stream (a frame every 100 s) whose client left ends at once: the gateway shuts
// down within its grace instead of sleeping out the 100 s to the next frame.
TEST_F(GatewayServiceTest, ASlowFrameStreamEndsSoonAfterItsClientLeaves) {
  grpc::ClientContext context;
  v1::StreamFramesRequest request;
  request.set_camera_id("wrist_camera");
  request.set_max_rate_hz(0.01);
  auto frames = stub_->StreamFrames(&context, request);
  v1::Frame frame;
  ASSERT_TRUE(frames->Read(&frame));
  context.TryCancel();
  (void)frames->Finish();
  const auto start = std::chrono::steady_clock::now();
  server_->Shutdown(std::chrono::milliseconds(500));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST_F(GatewayServiceTest, StreamsFramesAndStatesUntilCancelled) {
  grpc::ClientContext frames_context;
  v1::StreamFramesRequest frames_request;
  frames_request.set_camera_id("wrist_camera");
  auto frames = stub_->StreamFrames(&frames_context, frames_request);
  v1::Frame frame;
  int64_t last = 0;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(frames->Read(&frame));
    EXPECT_GT(frame.stamp_ns(), last);
    last = frame.stamp_ns();
  }
  frames_context.TryCancel();
  while (frames->Read(&frame)) {
  }
  frames->Finish();

  grpc::ClientContext states_context;
  v1::StreamRobotStateRequest states_request;
  states_request.set_rate_hz(200);
  auto states = stub_->StreamRobotState(&states_context, states_request);
  v1::RobotState state;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(states->Read(&state));
    EXPECT_EQ(state.joints().name_size(), 11);  // the base's three, six arm joints, pan, tilt.
  }
  states_context.TryCancel();
  while (states->Read(&state)) {
  }
  states->Finish();

  grpc::ClientContext bad_context;
  v1::StreamRobotStateRequest bad;
  bad.set_rate_hz(5000);
  EXPECT_EQ(stub_->StreamRobotState(&bad_context, bad)->Finish().error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  grpc::ClientContext bad_frames_context;
  v1::StreamFramesRequest bad_frames;
  bad_frames.set_max_rate_hz(-1);
  EXPECT_EQ(stub_->StreamFrames(&bad_frames_context, bad_frames)->Finish().error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(GatewayServiceTest, AimsAtAnglesAtAPointAndByDefault) {
  v1::AimRequest request;
  request.mutable_angles()->set_pan(0.4);
  request.mutable_angles()->set_tilt(0.2);
  v1::AimResponse response;
  ASSERT_TRUE(Aim(request, &response).ok());
  EXPECT_NEAR(response.reached().pan(), 0.4, 1e-12);
  EXPECT_NEAR(Joint("ptu_tilt"), 0.2, 1e-12);
  EXPECT_GT(response.device_time_ns(), 0);

  v1::AimRequest look;
  look.mutable_look_at()->mutable_point()->set_x(1.5);  // arm base frame, on the ground.
  look.mutable_look_at()->mutable_point()->set_z(-0.35);
  ASSERT_TRUE(Aim(look, &response).ok());
  EXPECT_NEAR(response.reached().pan(), 0.0, 0.01);
  EXPECT_GT(response.reached().tilt(), 0.3);  // looking down.

  ASSERT_TRUE(Aim({}, &response).ok());
  EXPECT_NEAR(response.reached().tilt(), 0.45, 1e-12);  // the default scan window's centre.

  v1::AimRequest too_far;
  too_far.mutable_angles()->set_tilt(1.5);
  grpc::Status status = Aim(too_far, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("tilt 1.5 rad is outside the limits"));
  v1::AimRequest nan;
  nan.mutable_angles()->set_pan(NAN);
  EXPECT_EQ(Aim(nan, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::AimRequest unknown_frame = look;
  unknown_frame.mutable_look_at()->mutable_header()->set_frame_id("moon");
  status = Aim(unknown_frame, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("'moon'"));
}

TEST_F(GatewayServiceTest, AnEmptyScanSweepsTheDefaultWindowLineByLine) {
  std::vector<v1::ScanChunk> chunks;
  ASSERT_TRUE(Scan({}, &chunks).ok());
  ASSERT_GT(chunks.size(), 20u);
  const v1::PointCloud& layout = chunks.front().cloud().layout();
  EXPECT_EQ(layout.header().frame_id(), "lidar_link");
  EXPECT_EQ(layout.point_step(), 12u);
  EXPECT_EQ(layout.fields_size(), 3);
  size_t points = 0;
  int64_t last_stamp = 0;
  for (size_t i = 0; i + 1 < chunks.size(); ++i) {
    const v1::ScanChunk& c = chunks[i];
    EXPECT_EQ(c.cloud().data().size() % 12, 0u);
    points += c.cloud().data().size() / 12;
    EXPECT_EQ(c.cloud().sensor_pose().header().frame_id(), "odom");
    EXPECT_EQ(c.cloud().sensor_pose().child_frame_id(), "lidar_link");
    EXPECT_GT(c.cloud().sensor_pose().header().stamp_ns(), last_stamp);
    last_stamp = c.cloud().sensor_pose().header().stamp_ns();
    EXPECT_EQ(c.joint_state().name_size(), 11);
  }
  EXPECT_GT(points, 10000u);
  EXPECT_TRUE(chunks.back().last());
  EXPECT_GT(chunks.back().device_time_ns(), 1'000'000'000);  // 0.7 rad at 0.35 rad/s.

  v1::ScanRequest look;
  look.set_use_look_at(true);
  look.mutable_look_at()->mutable_point()->set_x(1.2);
  look.mutable_look_at()->mutable_point()->set_z(-0.3);
  look.set_extent_m(0.5);
  ASSERT_TRUE(Scan(look).ok());
  // Ground right beside the cart lies below the lowest tilt: the sweep moves inside the limits
  // (the nearest the lidar sees of it) instead of failing.
  v1::ScanRequest beside = look;
  beside.mutable_look_at()->mutable_point()->set_x(-0.3);
  beside.mutable_look_at()->mutable_point()->set_y(0.5);
  beside.mutable_look_at()->mutable_point()->set_z(0.0);
  const grpc::Status below = Scan(beside);
  EXPECT_TRUE(below.ok()) << below.error_message();

  v1::ScanRequest outside;
  outside.set_tilt_center(0.8);
  outside.set_tilt_range(0.4);
  const grpc::Status status = Scan(outside);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("leaves the tilt limits"));
}

// A depth camera on the PTU points at its window's centre and takes one frame, so only the centre
// must lie within the tilt limits. The orchestrator sends it a window a milliradian wide round the
// tilt it planned, and that tilt sits on the limit when the object lies beyond it.
TEST_F(GatewayServiceTest, APointedSensorsWindowIsCheckedAtTheTiltItLooksAt) {
  StartServer(0.0, ", variant: rgbd_ptu");
  grpc::ClientContext describe;
  v1::RobotDescription description;
  ASSERT_TRUE(stub_->GetRobotDescription(&describe, {}, &description).ok());
  ASSERT_EQ(description.ptu_joint_names_size(), 2);
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(description.urdf());
  ASSERT_TRUE(model.ok()) << model.status();
  const std::string& tilt_joint = description.ptu_joint_names(1);
  const double upper = model->joint(*model->FindJoint(tilt_joint)).limits.upper;

  v1::ScanRequest at_limit;
  at_limit.set_tilt_center(upper);
  at_limit.set_tilt_range(1e-3);
  std::vector<v1::ScanChunk> chunks;
  const grpc::Status taken = Scan(at_limit, &chunks);
  ASSERT_TRUE(taken.ok()) << taken.error_message();
  ASSERT_FALSE(chunks.empty());
  EXPECT_TRUE(chunks.back().last());
  EXPECT_NEAR(Joint(tilt_joint), upper, 1e-6);

  v1::ScanRequest beyond = at_limit;
  beyond.set_tilt_center(upper + 0.01);
  const grpc::Status refused = Scan(beyond);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("tilt_center"));
  EXPECT_THAT(refused.error_message(), HasSubstr("leaves the tilt limits"));
  EXPECT_THAT(refused.error_message(), HasSubstr(tilt_joint));
}

TEST_F(GatewayServiceTest, TrajectoriesRunToTheGoalAndBadOnesMoveNothing) {
  const double start = Joint("arm_joint_2");
  std::vector<v1::TrajectoryProgress> progress;
  ASSERT_TRUE(Execute(Move(-0.3, 1.0), &progress).ok());
  ASSERT_GT(progress.size(), 50u);
  EXPECT_TRUE(progress.back().done());
  EXPECT_EQ(progress.back().joint_state().name_size(), 6);
  EXPECT_NEAR(Joint("arm_joint_2"), start - 0.3, 1e-12);

  const v1::RobotState before = State();
  // Toward the nearer limit, 4 rad: past it; toward the farther, 1 rad in 0.5 s: 2 rad/s.
  const double toward_limit = Joint("arm_joint_2") < 0 ? -1.0 : 1.0;
  grpc::Status status = Execute(Move(4.0 * toward_limit, 8.0));  // past the 2.35 rad limit.
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("joint 'arm_joint_2' position"));
  status = Execute(Move(-toward_limit, 0.5));  // 2 rad/s.
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("over its velocity limit 0.628"));
  v1::ExecuteTrajectoryRequest unknown = Move(-0.1, 1.0);
  unknown.mutable_trajectory()->set_joint_names(0, "elbow");
  EXPECT_EQ(Execute(unknown).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::ExecuteTrajectoryRequest ragged = Move(-0.1, 1.0);
  ragged.mutable_trajectory()->mutable_points(1)->add_positions(0.0);
  EXPECT_EQ(Execute(ragged).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(State().joints().position().size(), before.joints().position().size());
  for (int i = 0; i < before.joints().position_size(); ++i) {
    EXPECT_EQ(State().joints().position(i), before.joints().position(i));
  }
}

TEST_F(GatewayServiceTest, AfterStopMotionIsRefusedUntilResume) {
  grpc::ClientContext stop_context;
  v1::GatewayStopRequest stop;
  stop.set_reason("operator pressed stop");
  v1::GatewayStopResponse stopped;
  ASSERT_TRUE(stub_->Stop(&stop_context, stop, &stopped).ok());
  EXPECT_TRUE(State().stopped());
  grpc::Status status = Execute(Move(-0.1, 1.0));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("operator pressed stop"));
  EXPECT_EQ(Scan({}).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  v1::AimResponse aimed;
  EXPECT_EQ(Aim({}, &aimed).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  grpc::ClientContext resume_context;
  v1::ResumeResponse resumed;
  ASSERT_TRUE(stub_->Resume(&resume_context, {}, &resumed).ok());
  EXPECT_FALSE(State().stopped());
  EXPECT_TRUE(Execute(Move(-0.1, 1.0)).ok());
}

// Real time from here on: motions take as long as on the robot.
class GatewayRealTimeTest : public GatewayServiceTest {
 protected:
  void SetUp() override { StartServer(1.0); }
};

TEST_F(GatewayRealTimeTest, ADroppedClientStopsTheArm) {
  const double start = Joint("arm_joint_2");
  {
    grpc::ClientContext context;
    auto reader = stub_->ExecuteTrajectory(&context, Move(-0.5, 2.0));
    v1::TrajectoryProgress progress;
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(reader->Read(&progress));
    context.TryCancel();
    while (reader->Read(&progress)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  // The arm halts: it stops changing, short of the goal.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double halted = Joint("arm_joint_2");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(Joint("arm_joint_2"), halted);
  EXPECT_FALSE(State().arm_moving());
  EXPECT_LT(start - halted, 0.25);
  EXPECT_GT(start - halted, 0.0);
}

TEST_F(GatewayRealTimeTest, StopEndsARunningTrajectoryAndASecondScanIsAborted) {
  grpc::ClientContext context;
  auto reader = stub_->ExecuteTrajectory(&context, Move(-0.5, 2.0));
  v1::TrajectoryProgress progress;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(reader->Read(&progress));
  grpc::ClientContext stop_context;
  v1::GatewayStopResponse stopped;
  ASSERT_TRUE(stub_->Stop(&stop_context, {}, &stopped).ok());
  while (reader->Read(&progress)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::ABORTED);
  const double halted = Joint("arm_joint_2");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(Joint("arm_joint_2"), halted);
  grpc::ClientContext resume_context;
  v1::ResumeResponse resumed;
  ASSERT_TRUE(stub_->Resume(&resume_context, {}, &resumed).ok());

  grpc::ClientContext scan_context;
  auto first = stub_->Scan(&scan_context, {});
  v1::ScanChunk chunk;
  ASSERT_TRUE(first->Read(&chunk));  // the first sweep is running.
  const grpc::Status second = Scan({});
  EXPECT_EQ(second.error_code(), grpc::StatusCode::ABORTED);
  EXPECT_THAT(second.error_message(), HasSubstr("already running"));
  scan_context.TryCancel();
  while (first->Read(&chunk)) {
  }
  first->Finish();
}

}  // namespace
}  // namespace designate
