// The bad-input suite: requests a careless or hostile client might send to each of the four
// services, table-driven. Each case checks the status code, that the message names the offending
// value or field, that every service still answers health, and that the state a client can see
// (the robot's joints and stop flag, the map, the loaded arm, the audit log) is unchanged.
//
// Requests are written in protobuf text format, so a case reads as what goes over the wire.
#include <gmock/gmock.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <functional>
#include <map>

#include "absl/strings/str_split.h"
#include "client/probe.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "tests/services/bad_input_cases.h"
#include "tests/services/in_process_stack.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

constexpr std::chrono::seconds kDeadline{20};

template <typename Message>
Message Parse(const std::string& text) {
  Message message;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &message)) << text;
  return message;
}

void SetDeadline(grpc::ClientContext* context) {
  context->set_deadline(std::chrono::system_clock::now() + kDeadline);
}

template <typename Stub, typename Request, typename Response>
grpc::Status Unary(Stub* stub,
                   grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
                   const std::string& text) {
  grpc::ClientContext context;
  SetDeadline(&context);
  Response response;
  return (stub->*method)(&context, Parse<Request>(text), &response);
}

/// A server stream read to its end (at most `max_reads` messages, then cancelled: a stream that
/// should have been refused but runs is cut, and its status is not OK for lack of an error).
template <typename Stub, typename Request, typename Response>
grpc::Status Streamed(Stub* stub,
                      std::unique_ptr<grpc::ClientReader<Response>> (Stub::*method)(
                          grpc::ClientContext*, const Request&),
                      const std::string& text, int max_reads = 1000) {
  grpc::ClientContext context;
  SetDeadline(&context);
  auto reader = (stub->*method)(&context, Parse<Request>(text));
  Response response;
  int reads = 0;
  while (reads < max_reads && reader->Read(&response)) ++reads;
  if (reads == max_reads) context.TryCancel();
  return reader->Finish();
}

/// InsertCloud: the chunks of `text` are separated by "---".
grpc::Status Insert(v1::Perception::Stub* stub, const std::string& text) {
  grpc::ClientContext context;
  SetDeadline(&context);
  v1::InsertCloudResponse response;
  auto writer = stub->InsertCloud(&context, &response);
  for (absl::string_view chunk : absl::StrSplit(text, "---")) {
    if (!writer->Write(Parse<v1::PointCloudChunk>(std::string(chunk)))) break;
  }
  writer->WritesDone();
  return writer->Finish();
}

/// What a client can see of the four services' state.
struct Observed {
  std::string joints, map, arm;
  bool stopped = false;
  int designations = 0;
  bool operator==(const Observed&) const = default;
};

class BadInputTest : public ::testing::TestWithParam<testing::BadInput> {
 protected:
  static void SetUpTestSuite() {
    chassis::ChassisConfig config;
    config.document =
        YAML::Load("{hardware_gateway: {time_scale: 0}, orchestrator: {audit_db: ':memory:'}}");
    peers_ = new chassis::PeerChannels;
    server_ = testing::StartFourServices(config, peers_).release();
    auto channel = server_->InProcessChannel();
    orchestrator_ = v1::Orchestrator::NewStub(channel).release();
    gateway_ = v1::HardwareGateway::NewStub(channel).release();
    perception_ = v1::Perception::NewStub(channel).release();
    kinematics_ = v1::Kinematics::NewStub(channel).release();
    // The orchestrator's session loads the rig's arm into kinematics; a plan-only designation
    // that ends at RAY is the cheapest way to start it.
    grpc::ClientContext context;
    auto reader = orchestrator_->Designate(
        &context, Parse<v1::DesignateRequest>("camera_id: 'mast_camera' pixel {u: -1}"));
    v1::DesignateEvent event;
    while (reader->Read(&event)) {
    }
    (void)reader->Finish();
    arm_ = new std::string(Observe().arm);
  }

  // A LoadRobot that should have been refused but was not replaces the arm: load the rig's again
  // so the cases after it run against the arm they were written for.
  void TearDown() override {
    if (Observe().arm == *arm_) return;
    grpc::ClientContext context;
    v1::RobotDescription description;
    ASSERT_TRUE(gateway_->GetRobotDescription(&context, {}, &description).ok());
    v1::LoadRobotRequest load;
    load.set_urdf(description.urdf());
    load.set_base_link(description.arm_base_link());
    load.set_tip_link(description.arm_tip_link());
    *load.mutable_end_effector() = description.end_effector();
    grpc::ClientContext load_context;
    v1::LoadRobotResponse loaded;
    ASSERT_TRUE(kinematics_->LoadRobot(&load_context, load, &loaded).ok());
  }
  static void TearDownTestSuite() {
    delete orchestrator_;
    delete gateway_;
    delete perception_;
    delete kinematics_;
    delete server_;
    delete peers_;
    delete arm_;
  }

  static Observed Observe() {
    Observed seen;
    {
      grpc::ClientContext context;
      v1::RobotState state;
      EXPECT_TRUE(gateway_->GetRobotState(&context, {}, &state).ok());
      seen.stopped = state.stopped();
      for (double q : state.joints().position()) seen.joints += absl::StrCat(q, " ");
    }
    {
      grpc::ClientContext context;
      v1::MapInfo map;
      EXPECT_TRUE(perception_->GetMapInfo(&context, {}, &map).ok());
      seen.map = absl::StrCat(map.points(), " points in ", map.scans(), " scans");
    }
    {
      grpc::ClientContext context;
      v1::Workspace workspace;
      const grpc::Status s = kinematics_->GetWorkspace(&context, {}, &workspace);
      seen.arm = s.ok() ? workspace.ShortDebugString() : s.error_message();
    }
    {
      grpc::ClientContext context;
      v1::ListDesignationsRequest request;
      request.set_limit(1000);
      v1::ListDesignationsResponse listed;
      EXPECT_TRUE(orchestrator_->ListDesignations(&context, request, &listed).ok());
      seen.designations = listed.designations_size();
    }
    return seen;
  }

  static grpc::Status Call(const testing::BadInput& c);

  static chassis::PeerChannels* peers_;
  static chassis::RunningServer* server_;
  static v1::Orchestrator::Stub* orchestrator_;
  static v1::HardwareGateway::Stub* gateway_;
  static v1::Perception::Stub* perception_;
  static v1::Kinematics::Stub* kinematics_;
  static std::string* arm_;  // the rig's arm as GetWorkspace describes it.
};

chassis::PeerChannels* BadInputTest::peers_ = nullptr;
chassis::RunningServer* BadInputTest::server_ = nullptr;
v1::Orchestrator::Stub* BadInputTest::orchestrator_ = nullptr;
v1::HardwareGateway::Stub* BadInputTest::gateway_ = nullptr;
v1::Perception::Stub* BadInputTest::perception_ = nullptr;
v1::Kinematics::Stub* BadInputTest::kinematics_ = nullptr;
std::string* BadInputTest::arm_ = nullptr;

grpc::Status BadInputTest::Call(const testing::BadInput& c) {
  using O = v1::Orchestrator::Stub;
  using G = v1::HardwareGateway::Stub;
  using P = v1::Perception::Stub;
  using K = v1::Kinematics::Stub;
  static const std::map<std::string, std::function<grpc::Status(const std::string&)>> rpcs = {
      {"Orchestrator.ListCameras",
       [](auto& t) { return Unary(orchestrator_, &O::ListCameras, t); }},
      {"Orchestrator.GetFrame", [](auto& t) { return Unary(orchestrator_, &O::GetFrame, t); }},
      {"Orchestrator.StreamFrames",
       [](auto& t) { return Streamed(orchestrator_, &O::StreamFrames, t, 3); }},
      {"Orchestrator.Designate", [](auto& t) { return Streamed(orchestrator_, &O::Designate, t); }},
      {"Orchestrator.Stop", [](auto& t) { return Unary(orchestrator_, &O::Stop, t); }},
      {"Orchestrator.ListDesignations",
       [](auto& t) { return Unary(orchestrator_, &O::ListDesignations, t); }},
      {"Orchestrator.GetDiagnostics",
       [](auto& t) { return Unary(orchestrator_, &O::GetDiagnostics, t); }},
      {"Orchestrator.GetReachView",
       [](auto& t) { return Unary(orchestrator_, &O::GetReachView, t); }},
      {"Orchestrator.WatchDesignations",
       [](auto& t) { return Streamed(orchestrator_, &O::WatchDesignations, t, 3); }},
      {"HardwareGateway.GetCameraInfo",
       [](auto& t) { return Unary(gateway_, &G::GetCameraInfo, t); }},
      {"HardwareGateway.GetFrame", [](auto& t) { return Unary(gateway_, &G::GetFrame, t); }},
      {"HardwareGateway.StreamFrames",
       [](auto& t) { return Streamed(gateway_, &G::StreamFrames, t, 3); }},
      {"HardwareGateway.GetRobotState",
       [](auto& t) { return Unary(gateway_, &G::GetRobotState, t); }},
      {"HardwareGateway.StreamRobotState",
       [](auto& t) { return Streamed(gateway_, &G::StreamRobotState, t, 3); }},
      {"HardwareGateway.Aim", [](auto& t) { return Unary(gateway_, &G::Aim, t); }},
      {"HardwareGateway.Scan", [](auto& t) { return Streamed(gateway_, &G::Scan, t); }},
      {"HardwareGateway.StreamScan",
       [](auto& t) { return Streamed(gateway_, &G::StreamScan, t, 3); }},
      {"HardwareGateway.ExecuteTrajectory",
       [](auto& t) { return Streamed(gateway_, &G::ExecuteTrajectory, t); }},
      {"HardwareGateway.DriveBase", [](auto& t) { return Streamed(gateway_, &G::DriveBase, t); }},
      {"HardwareGateway.DriveBaseVelocity",
       [](auto& t) { return Unary(gateway_, &G::DriveBaseVelocity, t); }},
      {"Perception.PixelToRay", [](auto& t) { return Unary(perception_, &P::PixelToRay, t); }},
      {"Perception.EstimatePoi", [](auto& t) { return Unary(perception_, &P::EstimatePoi, t); }},
      {"Perception.PlanScan", [](auto& t) { return Unary(perception_, &P::PlanScan, t); }},
      {"Perception.InsertCloud", [](auto& t) { return Insert(perception_, t); }},
      {"Perception.CastRay", [](auto& t) { return Unary(perception_, &P::CastRay, t); }},
      {"Perception.Refine", [](auto& t) { return Unary(perception_, &P::Refine, t); }},
      {"Perception.GetOccupiedVoxels",
       [](auto& t) { return Unary(perception_, &P::GetOccupiedVoxels, t); }},
      {"Kinematics.LoadRobot", [](auto& t) { return Unary(kinematics_, &K::LoadRobot, t); }},
      {"Kinematics.ComputeGoalPose",
       [](auto& t) { return Unary(kinematics_, &K::ComputeGoalPose, t); }},
      {"Kinematics.SolveIk", [](auto& t) { return Unary(kinematics_, &K::SolveIk, t); }},
      {"Kinematics.PlanPath", [](auto& t) { return Unary(kinematics_, &K::PlanPath, t); }},
      {"Kinematics.CheckPath", [](auto& t) { return Unary(kinematics_, &K::CheckPath, t); }},
  };
  const auto rpc = rpcs.find(c.rpc);
  if (rpc == rpcs.end())
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "no such rpc in the suite");
  return rpc->second(c.request);
}

TEST_P(BadInputTest, IsRefusedNamingTheValueAndChangesNothing) {
  const testing::BadInput& c = GetParam();
  const Observed before = Observe();
  const grpc::Status status = Call(c);
  EXPECT_EQ(status.error_code(), c.code) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr(c.names));
  for (const char* service : {"designate.v1.Orchestrator", "designate.v1.HardwareGateway",
                              "designate.v1.Perception", "designate.v1.Kinematics"}) {
    absl::StatusOr<std::string> health =
        client::CheckHealth(server_->InProcessChannel(), service, std::chrono::seconds(5));
    ASSERT_TRUE(health.ok()) << service << ": " << health.status();
    EXPECT_EQ(*health, "SERVING") << service;
  }
  Observed after = Observe();
  // A Designate that got past its request checks is kept in the audit log, refused or not.
  if (c.logged) after.designations -= 1;
  EXPECT_EQ(after, before) << "joints " << before.joints << " -> " << after.joints << "; map "
                           << before.map << " -> " << after.map << "; arm " << before.arm << " -> "
                           << after.arm << "; designations " << before.designations << " -> "
                           << after.designations;
}

INSTANTIATE_TEST_SUITE_P(All, BadInputTest, ::testing::ValuesIn(testing::BadInputCases()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace designate
