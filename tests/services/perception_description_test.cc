// Perception takes the robot from the gateway's description (the one source of truth): it answers
// UNAVAILABLE naming the gateway until described, follows a description that changes (a new
// content hash: the new robot's frames, and the map cleared), and keeps its own overrides.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "proto/wire/description_hash.h"
#include "proto/wire/status.h"
#include "services/chassis/server.h"
#include "services/hardware_gateway/proto_convert.h"
#include "services/perception/perception_service.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

/// A gateway that serves only GetRobotDescription, with a description the test changes.
class FakeGateway final : public v1::HardwareGateway::Service {
 public:
  void Set(v1::RobotDescription description) {
    description.set_content_hash(wire::ContentHash(description));
    std::lock_guard lock(mutex_);
    description_ = std::move(description);
    ready_ = true;
  }
  grpc::Status GetRobotDescription(grpc::ServerContext*, const v1::GetRobotDescriptionRequest*,
                                   v1::RobotDescription* out) override {
    std::lock_guard lock(mutex_);
    if (!ready_) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the rig is still starting");
    *out = description_;
    return grpc::Status::OK;
  }

 private:
  std::mutex mutex_;
  bool ready_ = false;
  v1::RobotDescription description_;
};

v1::RobotDescription Described(const std::string& arm_base_link) {
  v1::RobotDescription d;
  d.set_urdf(std::string(hardware::EmbeddedAsset("rigs/eod_rig.urdf")));
  d.set_arm_base_link(arm_base_link);
  d.set_arm_tip_link("arm_end_effector");
  return d;
}

class PerceptionDescriptionTest : public ::testing::Test {
 protected:
  void Start(const std::string& perception_yaml = "{}") {
    auto fake = std::make_unique<FakeGateway>();
    fake_ = fake.get();
    std::vector<chassis::NamedService> gateway;
    gateway.push_back({v1::HardwareGateway::service_full_name(), std::move(fake)});
    gateway_server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(gateway));
    peers_.SetAll(gateway_server_->InProcessChannel());
    const YAML::Node document =
        YAML::Load("perception: " + perception_yaml.substr(0, perception_yaml.size() - 1) +
                   (perception_yaml.size() > 2 ? ", " : "") +
                   "description_wait_s: 0.3, description_poll_s: 0.05}");
    absl::StatusOr<chassis::NamedService> perception =
        perception_service::BuildPerceptionService(document, "", &peers_);
    ASSERT_TRUE(perception.ok()) << perception.status();
    std::vector<chassis::NamedService> services;
    services.push_back(*std::move(perception));
    server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    stub_ = v1::Perception::NewStub(server_->InProcessChannel());
  }

  grpc::Status MapInfo(v1::MapInfo* info) {
    grpc::ClientContext context;
    return stub_->GetMapInfo(&context, {}, info);
  }
  /// Waits (up to 3 s) for the map frame to become `frame`.
  bool MapFrameBecomes(const std::string& frame) {
    for (int i = 0; i < 300; ++i) {
      v1::MapInfo info;
      if (MapInfo(&info).ok() && info.frame_id() == frame) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  grpc::Status InsertWall() {
    v1::PointCloudChunk chunk;
    chunk.mutable_layout()->mutable_header()->set_frame_id("arm_base_link");
    gateway_service::FillXyzLayout(chunk.mutable_layout());
    std::vector<Eigen::Vector3f> wall;
    for (int i = 0; i < 400; ++i)
      wall.emplace_back(1.5f, -0.2f + 0.01f * (i % 20), 0.01f * (i / 20));
    gateway_service::AppendXyz(wall, chunk.mutable_data());
    grpc::ClientContext context;
    v1::InsertCloudResponse response;
    auto writer = stub_->InsertCloud(&context, &response);
    writer->Write(chunk);
    writer->WritesDone();
    return writer->Finish();
  }

  chassis::PeerChannels peers_;
  FakeGateway* fake_ = nullptr;
  std::unique_ptr<chassis::RunningServer> gateway_server_, server_;
  std::unique_ptr<v1::Perception::Stub> stub_;
};

TEST_F(PerceptionDescriptionTest, UnavailableNamingTheGatewayUntilDescribed) {
  Start();
  v1::MapInfo info;
  const grpc::Status waiting = MapInfo(&info);
  EXPECT_EQ(waiting.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(waiting.error_message(), HasSubstr("no robot description from the gateway yet"));
  EXPECT_THAT(waiting.error_message(), HasSubstr("the rig is still starting"));
  EXPECT_EQ(InsertWall().error_code(), grpc::StatusCode::UNAVAILABLE);
  fake_->Set(Described("arm_base_link"));
  EXPECT_TRUE(MapFrameBecomes("arm_base_link"));
  EXPECT_TRUE(InsertWall().ok());
}

TEST_F(PerceptionDescriptionTest, FollowsADescriptionThatChangesAndClearsTheMap) {
  Start();
  fake_->Set(Described("arm_base_link"));
  ASSERT_TRUE(MapFrameBecomes("arm_base_link"));
  ASSERT_TRUE(InsertWall().ok());
  v1::MapInfo info;
  ASSERT_TRUE(MapInfo(&info).ok());
  EXPECT_GT(info.points(), 0u);
  fake_->Set(Described("mast_link"));  // another robot: its map frame.
  ASSERT_TRUE(MapFrameBecomes("mast_link"));
  ASSERT_TRUE(MapInfo(&info).ok());
  EXPECT_EQ(info.points(), 0u);  // points taken with the old robot are gone.
}

TEST_F(PerceptionDescriptionTest, ADescriptionItCannotUseIsNamedAndTheOldOneStays) {
  Start();
  fake_->Set(Described("no_such_link"));
  v1::MapInfo info;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const grpc::Status refused = MapInfo(&info);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(refused.error_message(), HasSubstr("the arm base link 'no_such_link' is not a link"));
  fake_->Set(Described("arm_base_link"));
  ASSERT_TRUE(MapFrameBecomes("arm_base_link"));
  fake_->Set(Described("no_such_link"));  // a later bad one: the good one keeps serving.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(MapInfo(&info).ok());
  EXPECT_EQ(info.frame_id(), "arm_base_link");
}

TEST_F(PerceptionDescriptionTest, ItsOwnOverridesWin) {
  Start("{map_frame: mast_link}");
  fake_->Set(Described("arm_base_link"));
  EXPECT_TRUE(MapFrameBecomes("mast_link"));
}

}  // namespace
}  // namespace designate
