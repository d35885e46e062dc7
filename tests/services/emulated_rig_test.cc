// Whole designations through the real drivers (hokuyo_scip2, flir_ptu) against their
// wire-protocol emulators on loopback, in real time; the device faults a real rig has end each in
// the right code naming the device, with the arm unmoved, and the next designation recovers
// without restarting anything. GetDiagnostics reports the devices.
#include "hardware_gateway/emulators/emulated_rig.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "designate/v1/orchestrator.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/services/in_process_stack.h"
#include "tests/services/sim_truth.h"
#include "tests/support/wait.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

class EmulatedRigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto emulated = hardware::emulator::EmulatedRig::Start();
    ASSERT_TRUE(emulated.ok()) << emulated.status();
    emulated_ = *std::move(emulated);
    chassis::ChassisConfig config;
    YAML::Node gateway = YAML::Load(emulated_->GatewaySection());
    config.document["hardware_gateway"] = gateway;
    config.document["orchestrator"]["audit_db"] = ":memory:";
    server_ = testing::StartFourServices(config, &peers_);
    stub_ = v1::Orchestrator::NewStub(server_->InProcessChannel());
    gateway_ = v1::HardwareGateway::NewStub(server_->InProcessChannel());
    model_ = testing::DescribedModel(*gateway_);
  }
  void TearDown() override {
    server_.reset();
    peers_.SetAll(nullptr);
  }

  /// A plan-only designation of the red box's top.
  grpc::Status DesignateBox(std::vector<v1::DesignateEvent>* events, testing::Click* click) {
    *click = testing::ClickOn(*gateway_, *model_, Eigen::Vector3d(1.05, 0.35, 0.12));
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = click->pixel;
    request.set_client_id("ocu-1");
    grpc::ClientContext context;
    auto reader = stub_->Designate(&context, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) events->push_back(event);
    return reader->Finish();
  }

  v1::DeviceDiagnostics Diagnostics(const std::string& id) {
    grpc::ClientContext context;
    v1::GetDiagnosticsResponse response;
    EXPECT_TRUE(stub_->GetDiagnostics(&context, {}, &response).ok());
    for (const auto& d : response.devices()) {
      if (d.id() == id) return d;
    }
    ADD_FAILURE() << "no device " << id;
    return {};
  }

  std::vector<double> ArmJoints() {
    const v1::RobotState state = testing::StateOf(*gateway_);
    std::vector<double> arm;
    for (int i = 0; i < state.joints().name_size(); ++i) {
      if (state.joints().name(i).starts_with("arm_")) arm.push_back(state.joints().position(i));
    }
    return arm;
  }

  std::unique_ptr<hardware::emulator::EmulatedRig> emulated_;
  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<robot_model::RobotModel> model_;
};

TEST_F(EmulatedRigTest, TheRedBoxDesignatesThroughTheRealDrivers) {
  std::vector<v1::DesignateEvent> events;
  testing::Click click;
  grpc::Status s = DesignateBox(&events, &click);
  ASSERT_TRUE(s.ok()) << s.error_code() << " " << s.error_message();
  const v1::DesignateResult& result = events.back().result();
  const Eigen::Vector3d refined(result.refined_poi().point().x(), result.refined_poi().point().y(),
                                result.refined_poi().point().z());
  EXPECT_LT((refined - click.truth_B).norm(), 0.03) << refined.transpose();
  const v1::DeviceDiagnostics lidar = Diagnostics("lidar");
  EXPECT_EQ(lidar.driver(), "hokuyo_scip2");
  EXPECT_EQ(lidar.state(), v1::DeviceDiagnostics::OK) << lidar.detail();
  EXPECT_NEAR(lidar.rate_hz(), 40, 15);
  EXPECT_EQ(Diagnostics("ptu").driver(), "flir_ptu");
  EXPECT_EQ(Diagnostics("mast_camera").state(), v1::DeviceDiagnostics::OK);
}

TEST_F(EmulatedRigTest, ALidarDropMidSweepIsUnavailableTheArmStaysAndTheNextDesignationWorks) {
  const std::vector<double> before = ArmJoints();
  hardware::emulator::HokuyoFaults faults;
  // The session has streamed since the rig started; drop a few scans into the sweep.
  faults.drop_after_scans = static_cast<int>(emulated_->lidar().scans_sent()) + 60;
  emulated_->lidar().SetFaults(faults);
  std::vector<v1::DesignateEvent> events;
  testing::Click click;
  grpc::Status s = DesignateBox(&events, &click);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("lidar 'lidar'"));
  EXPECT_EQ(ArmJoints(), before);
  events.clear();
  s = DesignateBox(&events, &click);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_GE(Diagnostics("lidar").counters().at("reconnects"), 1);
}

TEST_F(EmulatedRigTest, BadSumsAtTwoPercentAreCountedAndTheSweepStillDesignates) {
  hardware::emulator::HokuyoFaults faults;
  faults.checksum_error_rate = 0.02;
  emulated_->lidar().SetFaults(faults);
  std::vector<v1::DesignateEvent> events;
  testing::Click click;
  grpc::Status s = DesignateBox(&events, &click);
  EXPECT_TRUE(s.ok()) << s.error_message();
  // A sweep and the streaming around it: a few hundred scans, so a few bad ones (at 40 Hz, 2% of
  // scans is one every 1.25 s on average: wait for the first).
  const auto counted = [&] {
    const auto counters = Diagnostics("lidar").counters();
    return counters.contains("checksum_errors") && counters.at("checksum_errors") > 0;
  };
  EXPECT_TRUE(testing::WaitFor(counted, std::chrono::seconds(30), std::chrono::milliseconds(50)));
}

TEST_F(EmulatedRigTest, AStalledLidarIsDeadlineExceededNamingIt) {
  hardware::emulator::HokuyoFaults faults;
  faults.stall = true;
  emulated_->lidar().SetFaults(faults);
  std::vector<v1::DesignateEvent> events;
  testing::Click click;
  grpc::Status s = DesignateBox(&events, &click);
  EXPECT_TRUE(s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED ||
              s.error_code() == grpc::StatusCode::UNAVAILABLE)
      << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("lidar 'lidar'"));
  // The reader gives up on the silent connection within its own timeout and reports it down.
  v1::DeviceDiagnostics lidar;
  testing::WaitFor(
      [&] {
        lidar = Diagnostics("lidar");
        return lidar.state() != v1::DeviceDiagnostics::OK;
      },
      std::chrono::seconds(10), std::chrono::milliseconds(50));
  EXPECT_EQ(lidar.state(), v1::DeviceDiagnostics::DOWN) << lidar.detail();
  EXPECT_GE(lidar.counters().at("timeouts"), 1);
}

}  // namespace
}  // namespace designate
