// The Designate pipeline end to end over the four services in one in-process server, on the
// built-in simulated rig at time_scale 0.
#include <gmock/gmock.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "absl/strings/match.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/camera/camera_model.h"
#include "libs/robot_model/self_ray.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "tests/services/in_process_stack.h"
#include "tests/services/sim_truth.h"
#include "tests/support/wait.h"

namespace designate {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::Not;

/// Every stage message of a designation, a line each (for failure output and substring checks).
std::string Said(const std::vector<v1::DesignateEvent>& events) {
  std::string said;
  for (const v1::DesignateEvent& e : events) said += e.message() + "\n";
  return said;
}

class DesignateTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(0.0); }
  /// `gateway_keys`, `orchestrator_keys`: more keys of those sections ("variant: rgbd_mast").
  void Start(double time_scale, const std::string& gateway_keys = "",
             const std::string& orchestrator_keys = "") {
    // A stack started before goes first, its background threads with it (before_shutdown), and
    // the peers point nowhere until the new server listens.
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
    model_ = testing::DescribedModel(*gateway_);
  }

  v1::RobotState State() { return testing::StateOf(*gateway_); }
  Eigen::VectorXd Q(const v1::RobotState& state) { return testing::JointsOf(*model_, state); }
  testing::Click ClickOn(const Eigen::Vector3d& p_W) {
    return testing::ClickOn(*gateway_, *model_, p_W);
  }

  grpc::Status Designate(const v1::DesignateRequest& request,
                         std::vector<v1::DesignateEvent>* events) {
    grpc::ClientContext context;
    auto reader = stub_->Designate(&context, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) events->push_back(event);
    return reader->Finish();
  }

  /// One client's streams, each read to its first frame when opened.
  struct OpenStreams {
    std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
    std::vector<std::unique_ptr<grpc::ClientReader<v1::Frame>>> readers;
    size_t flowing = 0;  // the streams whose first frame came.
    void Close() {
      for (auto& context : contexts) context->TryCancel();
      for (auto& reader : readers) (void)reader->Finish();
    }
  };
  /// The per-client limit of StreamFrames streams, opened in turn.
  OpenStreams OpenTheLimit(const v1::StreamFramesRequest& request) {
    OpenStreams streams;
    for (size_t i = 0; i < orchestrator_service::kMaxStreamsPerClient; ++i) {
      streams.contexts.push_back(std::make_unique<grpc::ClientContext>());
      streams.readers.push_back(stub_->StreamFrames(streams.contexts.back().get(), request));
      v1::Frame frame;
      if (streams.readers.back()->Read(&frame)) ++streams.flowing;
    }
    return streams;
  }
  /// Whether a new stream gets its first frame within `within`, tried every `pause`.
  bool OpensWithin(const v1::StreamFramesRequest& request, std::chrono::milliseconds within,
                   std::chrono::milliseconds pause) {
    const auto deadline = std::chrono::steady_clock::now() + within;
    while (std::chrono::steady_clock::now() < deadline) {
      grpc::ClientContext probe;
      auto stream = stub_->StreamFrames(&probe, request);
      v1::Frame frame;
      const bool opened = stream->Read(&frame);
      probe.TryCancel();
      (void)stream->Finish();
      if (opened) return true;
      std::this_thread::sleep_for(pause);
    }
    return false;
  }

  /// A wrist-camera frame from the orchestrator, as the OCU gets it (a fatal failure without).
  void GetWristFrame(v1::Frame* frame) {
    grpc::ClientContext context;
    v1::GetFrameRequest get;
    get.set_camera_id("wrist_camera");
    ASSERT_TRUE(stub_->GetFrame(&context, get, frame).ok());
  }

  /// Clicks the middle of `frame` with its own stamp, as the OCU does: the camera pose at that
  /// stamp must be found (the designation gets past RAY's history lookup).
  void ExpectAClickOnItFindsTheCameraPose(const v1::Frame& frame) {
    v1::DesignateRequest request;
    request.set_camera_id("wrist_camera");
    request.mutable_pixel()->set_u(320);
    request.mutable_pixel()->set_v(240);
    request.set_frame_stamp_ns(frame.stamp_ns());
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(request, &events);
    EXPECT_THAT(status.error_message(), Not(HasSubstr("history"))) << status.error_message();
    EXPECT_THAT(status.error_message(), Not(HasSubstr("not known"))) << status.error_message();
    // With the arm stowed, the wrist camera's centre may show the robot itself: RAY found the
    // camera's pose at the stamp to tell that.
    if (absl::StrContains(status.error_message(), "shows the robot's own")) return;
    ASSERT_FALSE(events.empty()) << status.error_message();
    EXPECT_EQ(events.front().stage(), v1::RAY);
  }

  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<robot_model::RobotModel> model_;
};

TEST_F(DesignateTest, PlanOnlyThenExecuteOnTheRedBox) {
  const testing::Click click =
      ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12));  // the red box's top face.
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = click.pixel;
  request.set_client_id("ocu-1");
  const v1::RobotState before = State();
  std::vector<v1::DesignateEvent> events;
  grpc::Status status = Designate(request, &events);
  ASSERT_TRUE(status.ok()) << status.error_message();
  std::vector<v1::Stage> stages;
  for (const auto& e : events) {
    if (stages.empty() || stages.back() != e.stage()) stages.push_back(e.stage());
  }
  EXPECT_THAT(stages, ::testing::ElementsAre(v1::RAY, v1::ESTIMATE, v1::AIM, v1::SCAN, v1::REFINE,
                                             v1::GOAL, v1::IK, v1::PLAN, v1::DONE));
  const v1::DesignateResult& result = events.back().result();
  Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                          result.refined_poi().point().z());
  EXPECT_LT((refined - click.truth_B).norm(), 0.02)
      << "refined " << refined.transpose() << " truth " << click.truth_B.transpose();
  EXPECT_FALSE(result.executed());
  EXPECT_GT(result.path().points_size(), 1);
  const v1::RobotState after_plan = State();
  for (int i = 0; i < before.joints().name_size(); ++i) {
    if (before.joints().name(i).starts_with("arm_")) {
      EXPECT_EQ(after_plan.joints().position(i), before.joints().position(i))
          << before.joints().name(i);
    }
  }

  request.set_execute(true);
  events.clear();
  status = Designate(request, &events);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::DesignateResult& executed = events.back().result();
  EXPECT_TRUE(executed.executed());
  // FK of the arm's final joints puts the tool point within 1 cm of the goal.
  const Eigen::Vector3d goal(executed.goal_pose().position().x(),
                             executed.goal_pose().position().y(),
                             executed.goal_pose().position().z());
  EXPECT_LT((testing::ToolPosition(*gateway_, *model_) - goal).norm(), 0.01);

  grpc::ClientContext list_context;
  v1::ListDesignationsRequest list;
  v1::ListDesignationsResponse listed;
  ASSERT_TRUE(stub_->ListDesignations(&list_context, list, &listed).ok());
  ASSERT_EQ(listed.designations_size(), 2);
  EXPECT_EQ(listed.designations(0).outcome(), "OK");
  EXPECT_TRUE(listed.designations(0).result().executed());
  EXPECT_EQ(listed.designations(1).client_id(), "ocu-1");
  // The audit log keeps the result the DONE event streamed, field for field (no path or joint
  // repeated by filling the result twice).
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(listed.designations(0).result(), executed))
      << listed.designations(0).result().DebugString() << "\nvs\n"
      << executed.DebugString();
  EXPECT_EQ(listed.designations(0).result().path().points_size(), executed.path().points_size());
}

// Every kind of 3D sensor, on the built-in rig variant that carries it, designates the default
// scene's objects within 1 cm of their analytic surfaces, saying which sensor it used.
struct SensorCase {
  const char* variant;
  const char* sensor_id;
  v1::RangeSensorInfo::Kind kind;
  bool aims;    // the first designation aims (else: AIM says skipped).
  bool ground;  // the ground is sampled densely enough to designate (a 32-beam lidar's rings on
                // it lie 5 cm apart at 1.3 m: REFINE refuses it, "click again").
};
void PrintTo(const SensorCase& c, std::ostream* os) { *os << c.variant; }

class DesignateBySensorTest : public DesignateTest,
                              public ::testing::WithParamInterface<SensorCase> {
 protected:
  void SetUp() override { Start(0.0, std::string("variant: ") + GetParam().variant); }
};

TEST_P(DesignateBySensorTest, DesignatesEachObjectWithinACentimetre) {
  const SensorCase& c = GetParam();
  bool first = true;
  std::vector<Eigen::Vector3d> targets = {Eigen::Vector3d(1.05, 0.35, 0.12),  // the red box's
                                          Eigen::Vector3d(1.0, 0.3, 0.12)};   // top, twice.
  if (c.ground) targets.push_back(Eigen::Vector3d(0.8, 0.45, 0.0));
  for (const Eigen::Vector3d& p_W : targets) {
    const testing::Click click = ClickOn(p_W);
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = click.pixel;
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(request, &events);
    const std::string said = Said(events);
    ASSERT_TRUE(status.ok()) << c.variant << " at " << p_W.transpose() << ": "
                             << status.error_message() << "\n"
                             << said;
    const v1::DesignateResult& result = events.back().result();
    const Eigen::Vector3d refined(result.refined_poi().point().x(),
                                  result.refined_poi().point().y(),
                                  result.refined_poi().point().z());
    EXPECT_LT((refined - click.truth_B).norm(), 0.01)
        << c.variant << ": refined " << refined.transpose() << " truth "
        << click.truth_B.transpose();
    EXPECT_EQ(result.sensor_id(), c.sensor_id);
    EXPECT_EQ(result.sensor_kind(), c.kind);
    bool skipped = false;
    for (const v1::DesignateEvent& e : events) {
      skipped |= e.stage() == v1::AIM && absl::StartsWith(e.message(), "skipped: ");
    }
    if (first || !c.aims) {
      EXPECT_EQ(skipped, !c.aims) << c.variant;
    }
    first = false;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, DesignateBySensorTest,
    ::testing::Values(
        SensorCase{"rgbd_mast", "depth_camera", v1::RangeSensorInfo::FIXED_3D, false, true},
        SensorCase{"rgbd_ptu", "ptu_rgbd", v1::RangeSensorInfo::POINTED_3D, true, true},
        SensorCase{"lidar3d_mast", "lidar3d", v1::RangeSensorInfo::FIXED_3D, false, false}),
    [](const auto& param_info) { return std::string(param_info.param.variant); });

// A rig with two 3D sensors (the lidar on the PTU and a depth camera on the mast): the
// designation takes the one that sees the segment at the least device time, and Scan reaches each
// by id.
// GetDiagnostics over the orchestrator lists the gateway's devices and the orchestrator itself,
// with the count of every write it could not make (none here).
TEST_F(DesignateTest, TheOrchestratorReportsItsFailedWritesInDiagnostics) {
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12)).pixel;
  std::vector<v1::DesignateEvent> events;
  ASSERT_TRUE(Designate(request, &events).ok()) << Said(events);
  grpc::ClientContext context;
  v1::GetDiagnosticsResponse diagnostics;
  ASSERT_TRUE(stub_->GetDiagnostics(&context, {}, &diagnostics).ok());
  const v1::DeviceDiagnostics* own = nullptr;
  for (const v1::DeviceDiagnostics& d : diagnostics.devices()) {
    if (d.id() == "orchestrator") own = &d;
  }
  ASSERT_NE(own, nullptr);
  EXPECT_EQ(own->state(), v1::DeviceDiagnostics::OK) << own->last_error();
  EXPECT_EQ(own->counters().at("audit_write_failures"), 0);
  EXPECT_EQ(own->counters().at("joint_history_rejected"), 0);
  EXPECT_GT(diagnostics.devices_size(), 1);  // the gateway's devices too.
}

TEST_F(DesignateTest, ARigWithTwoSensorsUsesTheCheaperOne) {
  Start(0.0,
        "range_sensor: [{id: lidar, driver: sim, frame_id: lidar_link}, {id: depth_camera, "
        "driver: sim_rgbd, kind: fixed_3d, frame_id: mast_camera_optical_frame, width: 640, "
        "height: 480, fx: 525, fy: 525}]");
  grpc::ClientContext describe;
  v1::RobotDescription description;
  ASSERT_TRUE(gateway_->GetRobotDescription(&describe, {}, &description).ok());
  std::vector<std::string> sensors;
  for (const v1::DeviceInfo& d : description.devices())
    if (d.has_range_sensor()) sensors.push_back(d.range_sensor().id());
  EXPECT_THAT(sensors, ::testing::ElementsAre("lidar", "depth_camera"));

  const testing::Click click = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12));  // the red box's top.
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = click.pixel;
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(request, &events);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::DesignateResult& result = events.back().result();
  EXPECT_EQ(result.sensor_id(), "depth_camera");  // in view already: one frame, no PTU motion.
  bool one_frame = false;
  for (const v1::DesignateEvent& e : events)
    one_frame |=
        e.stage() == v1::SCAN && absl::StartsWith(e.message(), "took one frame of depth_camera");
  EXPECT_TRUE(one_frame);
  const Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                                result.refined_poi().point().z());
  EXPECT_LT((refined - click.truth_B).norm(), 0.01);

  for (const std::string id : {"lidar", "depth_camera"}) {
    grpc::ClientContext context;
    v1::ScanRequest scan;
    scan.set_sensor_id(id);
    auto reader = gateway_->Scan(&context, scan);
    v1::ScanChunk chunk;
    std::string frame;
    while (reader->Read(&chunk)) {
      if (chunk.cloud().has_layout()) frame = chunk.cloud().layout().header().frame_id();
    }
    EXPECT_TRUE(reader->Finish().ok()) << id;
    EXPECT_EQ(frame, id == "lidar" ? "lidar_link" : "mast_camera_optical_frame");
  }
  grpc::ClientContext context;
  v1::ScanRequest unknown;
  unknown.set_sensor_id("sonar");
  auto reader = gateway_->Scan(&context, unknown);
  v1::ScanChunk chunk;
  while (reader->Read(&chunk)) {
  }
  const grpc::Status refused = reader->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(refused.error_message(), HasSubstr("'sonar' is not a 3D sensor of this rig (lidar, "
                                                 "depth_camera)"));
}

// A continuous_3d sensor streams into perception's rolling map by itself: the designation scans
// nothing, waits only for a frame newer than the click, and the map keeps a bounded window.
TEST_F(DesignateTest, AStreamingLidarFeedsARollingMapThatDesignates) {
  Start(0.0,
        "range_sensor: {id: lidar3d, driver: sim_lidar3d, kind: continuous_3d, frame_id: "
        "mast_lidar3d_link, beams: 32, min_elevation_deg: -16, max_elevation_deg: 15, "
        "azimuth_step_deg: 0.2, noise_sigma_m: 0.01, rate_hz: 10}",
        "stream_wait_s: 20");  // a sanitizer build simulates a revolution in seconds.
  const testing::Click click = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12));  // the red box's top.
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = click.pixel;
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(request, &events);
  const std::string said = Said(events);
  ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << said;
  const v1::DesignateResult& result = events.back().result();
  EXPECT_EQ(result.sensor_id(), "lidar3d");
  EXPECT_EQ(result.sensor_kind(), v1::RangeSensorInfo::CONTINUOUS_3D);
  EXPECT_THAT(said, HasSubstr("skipped: lidar3d streams continuously"));
  EXPECT_THAT(said, HasSubstr("used lidar3d's stream"));
  const Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                                result.refined_poi().point().z());
  EXPECT_LT((refined - click.truth_B).norm(), 0.01);
  // Old frames age out (3 s of stamps behind the newest, at most 2 frames a second): after 5 s
  // of streaming (10 frames in a release build) the map holds a window's worth.
  auto perception = v1::Perception::NewStub(server_->InProcessChannel());
  const auto map_info = [&] {
    grpc::ClientContext context;
    v1::MapInfo info;
    EXPECT_TRUE(perception->GetMapInfo(&context, {}, &info).ok());
    return info;
  };
  ASSERT_TRUE(testing::WaitFor([&] { return map_info().scans() >= 2; }, std::chrono::seconds(15)));
  // Long enough for the stream to add many more frames than the window keeps.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  const v1::MapInfo info = map_info();
  EXPECT_GE(info.scans(), 2u);
  EXPECT_LE(info.scans(), 8u) << "the rolling map keeps a bounded window";
}

TEST_F(DesignateTest, StreamScanRefusesWhatItCannotStream) {
  const auto refused = [&](const std::string& sensor_id, double rate_hz) {
    grpc::ClientContext context;
    v1::StreamScanRequest request;
    request.set_sensor_id(sensor_id);
    request.set_rate_hz(rate_hz);
    auto reader = gateway_->StreamScan(&context, request);
    v1::ScanChunk chunk;
    while (reader->Read(&chunk)) {
    }
    return reader->Finish();
  };
  const grpc::Status swept = refused("lidar", 0);
  EXPECT_EQ(swept.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(swept.error_message(), HasSubstr("'lidar' is swept_2d, not continuous_3d"));
  EXPECT_EQ(refused("sonar", 0).error_code(), grpc::StatusCode::NOT_FOUND);
  Start(0.0,
        "range_sensor: {id: lidar3d, driver: sim_lidar3d, kind: continuous_3d, frame_id: "
        "mast_lidar3d_link}");
  const grpc::Status fast = refused("lidar3d", 1000);
  EXPECT_EQ(fast.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(fast.error_message(), HasSubstr("rate_hz must be in (0, 100]"));
}

// The OCU sends the clicked frame's own stamp. A still arm's state used to carry the stamp of its
// last change, so once the arm had been still for half a second the wrist camera's pose at the
// frame's stamp was "outside the kept joint-state history" and the click failed at RAY.
// A pixel showing the robot's own body is refused at RAY naming the link, before any device
// moves (it used to be designated on whatever lay hidden behind the robot). The pixel is the
// first on a 16-pixel grid of each camera's image whose ray meets a link of the robot nearer than
// anything of the scene.
TEST_F(DesignateTest, AClickOnTheRobotItselfIsRefusedNamingTheLink) {
  const v1::RobotState before = State();
  const Eigen::VectorXd q = Q(before);
  const hardware::Scene scene = *hardware::LoadScene("objects_on_ground");
  const hardware::ShapeSet world(scene.ground, scene.objects);
  int refused = 0;
  for (const std::string camera_id : {"mast_camera", "chassis_camera", "wrist_camera"}) {
    grpc::ClientContext context;
    v1::GetCameraInfoRequest get;
    get.set_camera_id(camera_id);
    v1::CameraInfo info;
    ASSERT_TRUE(gateway_->GetCameraInfo(&context, get, &info).ok());
    const camera::CameraModel camera = *wire::CameraModelFromProto(info);
    const Eigen::Isometry3d X_WC =
        model_->CalcLinkPose(*model_->FindLink(info.header().frame_id()), q);
    std::optional<std::pair<Eigen::Vector2d, std::string>> on_robot;
    for (int v = 8; v < camera.height() && !on_robot; v += 16) {
      for (int u = 8; u < camera.width() && !on_robot; u += 16) {
        const absl::StatusOr<Eigen::Vector3d> d_C = camera.PixelToRay(Eigen::Vector2d(u, v));
        if (!d_C.ok()) continue;
        const Eigen::Vector3d d_W = X_WC.linear() * d_C->normalized();
        const std::optional<robot_model::SelfRayHit> robot =
            robot_model::FirstSelfHit(*model_, q, X_WC.translation(), d_W);
        if (!robot) continue;
        const auto scene_hit = world.Cast(X_WC.translation(), d_W, 1e-4, 50);
        if (scene_hit && scene_hit->distance < robot->distance_m) continue;
        on_robot.emplace(Eigen::Vector2d(u, v), robot->link_name);
      }
    }
    if (!on_robot) continue;  // this camera does not see the robot.
    v1::DesignateRequest request;
    request.set_camera_id(camera_id);
    request.mutable_pixel()->set_u(on_robot->first.x());
    request.mutable_pixel()->set_v(on_robot->first.y());
    request.set_execute(true);
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(request, &events);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
        << camera_id << ": " << status.error_message();
    EXPECT_THAT(status.error_message(),
                HasSubstr("shows the robot's own " + on_robot->second + ","))
        << camera_id;
    for (const v1::DesignateEvent& e : events) EXPECT_EQ(e.stage(), v1::RAY) << e.message();
    ++refused;
  }
  EXPECT_GT(refused, 0) << "no camera of the rig sees the robot";
  EXPECT_THAT(State().joints().position(), ElementsAreArray(before.joints().position()));
}

TEST_F(DesignateTest, AWristCameraFrameStampedAfterTheArmStoppedFindsItsPose) {
  v1::DesignateRequest outside;  // starts the orchestrator's session (and its joint history).
  outside.set_camera_id("wrist_camera");
  outside.mutable_pixel()->set_u(-1);
  std::vector<v1::DesignateEvent> ignored;
  EXPECT_EQ(Designate(outside, &ignored).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the arm has been still a while.
  v1::Frame frame;
  ASSERT_NO_FATAL_FAILURE(GetWristFrame(&frame));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ExpectAClickOnItFindsTheCameraPose(frame);
}

// The very first click after the orchestrator started, on a frame captured before its session
// (and its joint history) began: the camera pose comes from the gateway's own joint history.
TEST_F(DesignateTest, TheFirstClickOnAFrameFromBeforeTheSessionFindsItsPose) {
  v1::Frame frame;
  ASSERT_NO_FATAL_FAILURE(GetWristFrame(&frame));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ExpectAClickOnItFindsTheCameraPose(frame);
}

// The gateway answers the joints at a past stamp from its own history, and refuses a stamp it
// cannot know (negative, after its clock, before its history) naming stamp_ns.
TEST_F(DesignateTest, TheGatewayAnswersTheJointsAtAPastStamp) {
  const auto state_at = [&](int64_t stamp_ns, v1::RobotState* state) {
    grpc::ClientContext context;
    v1::GetRobotStateRequest request;
    request.set_stamp_ns(stamp_ns);
    return gateway_->GetRobotState(&context, request, state);
  };
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the rig has some history.
  v1::RobotState now;
  ASSERT_TRUE(state_at(0, &now).ok());
  const int64_t now_ns = now.joints().header().stamp_ns();
  v1::RobotState then;
  ASSERT_TRUE(state_at(now_ns - 100'000'000, &then).ok());
  EXPECT_EQ(then.joints().header().stamp_ns(), now_ns - 100'000'000);
  EXPECT_EQ(then.joints().name_size(), now.joints().name_size());
  EXPECT_THAT(then.joints().position(), ElementsAreArray(now.joints().position()));  // still.
  for (const auto& [stamp_ns, code] : std::vector<std::pair<int64_t, grpc::StatusCode>>{
           {-1, grpc::StatusCode::INVALID_ARGUMENT},
           {std::numeric_limits<int64_t>::max(), grpc::StatusCode::OUT_OF_RANGE},
           {1, grpc::StatusCode::OUT_OF_RANGE}}) {
    v1::RobotState refused;
    const grpc::Status status = state_at(stamp_ns, &refused);
    EXPECT_EQ(status.error_code(), code) << stamp_ns;
    EXPECT_THAT(status.error_message(), HasSubstr("stamp_ns")) << stamp_ns;
  }
}

// A clicked frame cannot be stamped after the robot's clock, nor before the epoch.
TEST_F(DesignateTest, AFrameStampInTheFutureOrNegativeIsRefused) {
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  request.mutable_pixel()->set_u(640);
  request.mutable_pixel()->set_v(500);
  request.set_frame_stamp_ns(std::numeric_limits<int64_t>::max());
  std::vector<v1::DesignateEvent> events;
  grpc::Status status = Designate(request, &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_THAT(status.error_message(), HasSubstr("frame_stamp_ns"));
  request.set_frame_stamp_ns(-5);
  status = Designate(request, &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("frame_stamp_ns must be >= 0"));
}

// Valid clicks at the edges of the mast camera's view: the bottom rows asked for sweep windows
// beyond the tilt limits (INVALID_ARGUMENT at AIM or SCAN), and the centre column's ray lies in a
// voxel boundary plane (it crossed no voxel, where the next column's ray found the object).
// Whatever the outcome (an object out of reach, the robot's own cart below the view), the click
// itself is never refused, and the centre column answers as its neighbour does.
TEST_F(DesignateTest, ClicksAtTheEdgesOfTheViewAreNeverRefusedAsArguments) {
  auto designate = [&](double u, double v) {
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    request.mutable_pixel()->set_u(u);
    request.mutable_pixel()->set_v(v);
    std::vector<v1::DesignateEvent> events;
    return Designate(request, &events);
  };
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {640, 719}, {100, 719}, {1200, 719}, {0, 719}, {1279, 719}, {640, 700}}) {
    const grpc::Status status = designate(u, v);
    EXPECT_NE(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << u << "," << v << ": " << status.error_message();
  }
  for (double v : {560.0, 450.0}) {
    EXPECT_EQ(designate(640, v).error_code(), designate(641, v).error_code()) << "row " << v;
  }
}

// A client that opens stream after stream is refused once it holds the limit, and the others'
// streams go on.
TEST_F(DesignateTest, StreamsOverTheLimitPerClientAreResourceExhausted) {
  v1::StreamFramesRequest request;
  request.set_camera_id("mast_camera");
  request.set_max_rate_hz(1);
  OpenStreams streams = OpenTheLimit(request);
  ASSERT_EQ(streams.flowing, orchestrator_service::kMaxStreamsPerClient);  // open and flowing.
  grpc::ClientContext one_more;
  auto refused = stub_->StreamFrames(&one_more, request);
  v1::Frame frame;
  EXPECT_FALSE(refused->Read(&frame));
  const grpc::Status status = refused->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("per client"));
  streams.Close();
  // The streams ended: their slots are free again once the server's handlers return.
  EXPECT_TRUE(OpensWithin(request, std::chrono::seconds(5), std::chrono::milliseconds(100)));
}

// A slow stream (a frame every 100 s) whose client leaves frees its slot at once, not at its next
// frame: the orchestrator cancels its own stream from the gateway when the client goes.
TEST_F(DesignateTest, ASlowStreamsSlotIsFreedAsSoonAsItsClientLeaves) {
  v1::StreamFramesRequest request;
  request.set_camera_id("mast_camera");
  request.set_max_rate_hz(0.01);
  OpenStreams first = OpenTheLimit(request);
  EXPECT_EQ(first.flowing, orchestrator_service::kMaxStreamsPerClient);  // first frames at once.
  first.Close();
  // Within 2 s (the next frames are 100 s away), every slot is open again.
  ASSERT_TRUE(OpensWithin(request, std::chrono::seconds(2), std::chrono::milliseconds(50)))
      << "a slot was still held 2 s after its client left";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the probe's own slot.
  OpenStreams second = OpenTheLimit(request);
  EXPECT_EQ(second.flowing, orchestrator_service::kMaxStreamsPerClient);
  second.Close();
}

TEST_F(DesignateTest, BadRequestsFailNamingTheStageAndNothingMoves) {
  const v1::RobotState before = State();
  v1::DesignateRequest unknown;
  unknown.set_camera_id("nose_camera");
  unknown.set_execute(true);
  std::vector<v1::DesignateEvent> events;
  grpc::Status status = Designate(unknown, &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("RAY: gateway"));
  v1::DesignateRequest outside;
  outside.set_camera_id("mast_camera");
  outside.mutable_pixel()->set_u(5000);
  outside.set_execute(true);
  status = Designate(outside, &events);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("RAY: perception"));
  v1::DesignateRequest nan = outside;
  nan.mutable_pixel()->set_u(NAN);
  EXPECT_EQ(Designate(nan, &events).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Q(State()), Q(before));
  grpc::ClientContext list_context;
  v1::ListDesignationsResponse listed;
  ASSERT_TRUE(stub_->ListDesignations(&list_context, {}, &listed).ok());
  EXPECT_EQ(listed.designations_size(), 3);
  EXPECT_EQ(listed.designations(2).outcome(), "NOT_FOUND");
}

// The sweep is skipped only when the last one covered the new ray's window: the same click again
// reuses the map, a click elsewhere sweeps anew (a hit from a sweep aimed elsewhere can be a grazed
// edge in front of the object).
TEST_F(DesignateTest, ReusesTheMapOnlyForARayTheLastSweepCovered) {
  const auto stages_of = [&](const testing::Click& click, bool* reused) {
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = click.pixel;
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(request, &events);
    // The pipe lies at the edge of the arm's reach: IK may say OUT_OF_RANGE after the refine.
    EXPECT_TRUE(status.ok() || absl::StartsWith(status.error_message(), "IK:"))
        << status.error_message();
    std::vector<v1::Stage> stages;
    *reused = false;
    for (const auto& e : events) {
      stages.push_back(e.stage());
      *reused = *reused || absl::StrContains(e.message(), "skipped the sweep");
      if (e.stage() == v1::REFINE) {
        const Eigen::Vector3d p(e.point().point().x(), e.point().point().y(),
                                e.point().point().z());
        EXPECT_LT((p - click.truth_B).norm(), 0.02)
            << "refined " << p.transpose() << " truth " << click.truth_B.transpose();
      }
    }
    return stages;
  };
  const testing::Click box = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12));
  const testing::Click pipe = ClickOn(Eigen::Vector3d(1.1, -0.3, 0.08));
  bool reused = true;
  EXPECT_THAT(stages_of(box, &reused), ::testing::Contains(v1::AIM));
  EXPECT_FALSE(reused);
  EXPECT_THAT(stages_of(box, &reused), ::testing::Not(::testing::Contains(v1::AIM)));
  EXPECT_TRUE(reused) << "the same click right after its sweep";
  EXPECT_THAT(stages_of(pipe, &reused), ::testing::Contains(v1::AIM));
  EXPECT_FALSE(reused) << "another object, another window";
}

// Motions take a fifth of their real time here, so two executions overlap.
class DesignateSlowTest : public DesignateTest {
 protected:
  void SetUp() override { Start(0.2); }
};

TEST_F(DesignateSlowTest, TwoClientsExecutingAtOnceOnlyOneMovesAndPlansStillRun) {
  const testing::Click click = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12));
  const auto request_for = [&](const std::string& client) {
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = click.pixel;
    request.set_execute(true);
    request.set_client_id(client);
    return request;
  };
  grpc::Status first, second;
  std::vector<v1::DesignateEvent> first_events, second_events;
  std::thread a([&] { first = Designate(request_for("ocu-a"), &first_events); });
  std::this_thread::sleep_for(
      std::chrono::milliseconds(200));  // ocu-a holds the arm from its start.
  second = Designate(request_for("ocu-b"), &second_events);
  // Plan-only requests still run while ocu-a holds the arm.
  v1::DesignateRequest plan = request_for("ocu-c");
  plan.set_execute(false);
  std::vector<v1::DesignateEvent> plan_events;
  const grpc::Status planned = Designate(plan, &plan_events);
  a.join();
  EXPECT_TRUE(first.ok()) << first.error_message();
  EXPECT_TRUE(planned.ok()) << "plan-only while another executes: " << planned.error_message();
  EXPECT_EQ(second.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(second.error_message(), HasSubstr("held by client 'ocu-a'"));
  ASSERT_FALSE(first_events.empty());
  EXPECT_TRUE(first_events.back().result().executed());
}

// Stop from a client that holds nothing halts a running execution; Resume lets motion go on. On
// the swept lidar and on a fixed depth camera.
class StopBySensorTest : public DesignateTest, public ::testing::WithParamInterface<const char*> {
 protected:
  void SetUp() override { Start(0.2, std::string("variant: ") + GetParam()); }
};

TEST_P(StopBySensorTest, StopFromAnyClientHaltsARunningExecution) {
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = ClickOn(Eigen::Vector3d(1.05, 0.35, 0.12)).pixel;
  request.set_execute(true);
  request.set_client_id("ocu-a");
  std::atomic<bool> moving{false};
  grpc::Status status;
  std::thread a([&] {
    grpc::ClientContext context;
    auto reader = stub_->Designate(&context, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) {
      if (event.stage() == v1::MOVE) moving = true;
    }
    status = reader->Finish();
  });
  ASSERT_TRUE(testing::WaitFor([&] { return moving.load(); }, std::chrono::seconds(60)))
      << "the execution never started moving";
  grpc::ClientContext stop_context;
  v1::StopRequest stop;
  stop.set_client_id("ocu-z");
  v1::StopResponse stopped;
  ASSERT_TRUE(stub_->Stop(&stop_context, stop, &stopped).ok());
  a.join();
  // The orchestrator cancels the designation first (its call to the gateway with it), and the
  // gateway latches the Stop.
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("MOVE: the designation was cancelled; the arm "
                                                "stopped (by a Stop)"));
  EXPECT_TRUE(State().stopped());
  const Eigen::VectorXd halted = Q(State());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(Q(State()), halted);
  grpc::ClientContext resume_context;
  v1::OrchestratorResumeResponse resumed;
  ASSERT_TRUE(stub_->Resume(&resume_context, {}, &resumed).ok());
  EXPECT_FALSE(State().stopped());
}

INSTANTIATE_TEST_SUITE_P(Kinds, StopBySensorTest, ::testing::Values("lidar_ptu", "rgbd_mast"),
                         [](const auto& param_info) { return std::string(param_info.param); });

}  // namespace
}  // namespace designate
