// The system test's ground-truth checks, run by executables_test.sh against the four server
// executables as separate processes (DESIGNATE_ORCHESTRATOR and DESIGNATE_GATEWAY hold their
// loopback addresses; the gateway runs the default sim scene at time_scale 0). Not registered
// with ctest on its own: without a running stack it has nothing to test.
#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "designate/v1/orchestrator.grpc.pb.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/services/sim_truth.h"

namespace designate {
namespace {

std::string Address(const char* variable) {
  const char* value = std::getenv(variable);
  return value == nullptr ? "" : value;
}

class SystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string orchestrator = Address("DESIGNATE_ORCHESTRATOR"),
                      gateway = Address("DESIGNATE_GATEWAY");
    ASSERT_FALSE(orchestrator.empty() || gateway.empty())
        << "set DESIGNATE_ORCHESTRATOR and DESIGNATE_GATEWAY to a running stack "
           "(executables_test.sh does)";
    stub_ = v1::Orchestrator::NewStub(
        grpc::CreateChannel(orchestrator, grpc::InsecureChannelCredentials()));
    gateway_ = v1::HardwareGateway::NewStub(
        grpc::CreateChannel(gateway, grpc::InsecureChannelCredentials()));
    grpc::ClientContext context;
    v1::RobotDescription description;
    ASSERT_TRUE(gateway_->GetRobotDescription(&context, {}, &description).ok());
    absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(description.urdf());
    ASSERT_TRUE(model.ok()) << model.status();
    model_ = std::make_unique<robot_model::RobotModel>(*std::move(model));
  }

  grpc::Status Designate(const v1::DesignateRequest& request,
                         std::vector<v1::DesignateEvent>* events) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    auto reader = stub_->Designate(&context, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) events->push_back(event);
    return reader->Finish();
  }

  v1::DesignateRequest Request(const v1::Pixel& pixel, bool execute) const {
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() = pixel;
    request.set_execute(execute);
    request.set_client_id("system-test");
    return request;
  }

  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<robot_model::RobotModel> model_;
};

// Clicks on each object of the default scene, plan only. Within the arm's reach the refined POI
// lies within 2 cm of the true surface point along the clicked ray; beyond it the designation
// suggests an approach (OUT_OF_RANGE) or names what blocks one. The arm's joints never change.
TEST_F(SystemTest, RefinedPoiOnKnownObjectsAndPlansLeaveTheArm) {
  struct Object {
    const char* name;
    Eigen::Vector3d p_W;  // a point on its top, rig root frame.
    bool in_reach;        // within the workspace sphere (centre 0.3, 0, 0.50 m; radius 1.06 m).
  };
  for (const Object& object :
       {Object{"red_box", {1.05, 0.35, 0.12}, true}, Object{"pipe", {1.1, -0.3, 0.08}, true},
        Object{"ball", {1.45, 0.0, 0.18}, false}, Object{"canister", {1.6, 0.55, 0.12}, false}}) {
    SCOPED_TRACE(object.name);
    const testing::Click click = testing::ClickOn(*gateway_, *model_, object.p_W);
    const v1::RobotState before = testing::StateOf(*gateway_);
    std::vector<v1::DesignateEvent> events;
    const grpc::Status status = Designate(Request(click.pixel, false), &events);
    std::string trace;
    for (const auto& e : events) trace += "\n  " + v1::Stage_Name(e.stage()) + ": " + e.message();
    if (object.in_reach) {
      EXPECT_TRUE(status.ok() || status.error_code() == grpc::StatusCode::OUT_OF_RANGE)
          << status.error_message() << trace;
      const v1::DesignateEvent* refine = nullptr;
      for (const auto& e : events) {
        if (e.stage() == v1::REFINE && e.has_point()) refine = &e;
      }
      ASSERT_NE(refine, nullptr) << "no refined POI: " << status.error_message() << trace;
      const Eigen::Vector3d refined(refine->point().point().x(), refine->point().point().y(),
                                    refine->point().point().z());
      EXPECT_LT((refined - click.truth_B).norm(), 0.02)
          << "refined " << refined.transpose() << " truth " << click.truth_B.transpose();
    } else {
      // The cart could drive: an approach is suggested (plan-only moves nothing), or refused
      // naming what blocks it (the canister lies behind the red box, which also hides part of
      // it from the lidar: REFINE may ask for another click).
      EXPECT_THAT(status.error_code(), ::testing::AnyOf(grpc::StatusCode::OUT_OF_RANGE,
                                                        grpc::StatusCode::FAILED_PRECONDITION))
          << status.error_message() << trace;
      EXPECT_THAT(status.error_message(),
                  ::testing::AnyOf(::testing::HasSubstr("APPROACH: out of the arm's reach"),
                                   ::testing::HasSubstr("an obstacle in the map"),
                                   ::testing::StartsWith("REFINE: cannot tell")));
    }
    const v1::RobotState after = testing::StateOf(*gateway_);
    ASSERT_EQ(after.joints().name_size(), before.joints().name_size());
    for (int i = 0; i < before.joints().name_size(); ++i) {
      const std::string& joint = before.joints().name(i);
      if (joint.starts_with("arm_") || joint.starts_with("base_")) {
        EXPECT_EQ(after.joints().position(i), before.joints().position(i))
            << joint << " moved in a plan-only designation";
      }
    }
  }
}

// Execute on the red box: FK of the arm's final joints is within 1 cm of the goal.
TEST_F(SystemTest, ExecuteReachesTheGoal) {
  const testing::Click click = testing::ClickOn(*gateway_, *model_, {1.05, 0.35, 0.12});
  std::vector<v1::DesignateEvent> events;
  const grpc::Status status = Designate(Request(click.pixel, true), &events);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::DesignateResult& result = events.back().result();
  ASSERT_TRUE(result.executed());
  const Eigen::Vector3d goal(result.goal_pose().position().x(), result.goal_pose().position().y(),
                             result.goal_pose().position().z());
  EXPECT_LT((testing::ToolPosition(*gateway_, *model_) - goal).norm(), 0.01);
}

}  // namespace
}  // namespace designate
