// The kinematics service's implemented RPCs over a real in-process server.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "designate/v1/kinematics.grpc.pb.h"
#include "services/chassis/server.h"
#include "services/kinematics/build.h"
#include "tests/support/shared_data.h"

namespace designate {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

class KinematicsServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<chassis::NamedService> services;
    services.push_back(*kinematics_service::BuildKinematicsService(YAML::Node()));
    server_ = *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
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

  std::string Jaco() const { return testing::ReadFile(testing::SharedRobot("kinova_jaco_j2n6s300.urdf")); }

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
  v1::LoadRobotResponse response;
  grpc::Status status = Load(Jaco(), "j2n6s300_link_base", "j2n6s300_end_effector", &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.robot_name(), "j2n6s300");
  EXPECT_EQ(response.link_count(), 16u);
  EXPECT_THAT(response.joint_names(),
              ElementsAre("j2n6s300_joint_1", "j2n6s300_joint_2", "j2n6s300_joint_3",
                          "j2n6s300_joint_4", "j2n6s300_joint_5", "j2n6s300_joint_6"));
  v1::Workspace workspace;
  ASSERT_TRUE(Workspace(&workspace).ok());
  EXPECT_EQ(workspace.frame_id(), "j2n6s300_link_base");
  EXPECT_NEAR(workspace.sphere().center().z(), 0.15675, 1e-12);
  EXPECT_NEAR(workspace.sphere().radius(), 1.0445, 1e-4);
  EXPECT_EQ(workspace.lowest_joint(), "j2n6s300_joint_1");
}

TEST_F(KinematicsServiceTest, BadRequestsAreInvalidArgumentsAndKeepTheLoadedRobot) {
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

TEST_F(KinematicsServiceTest, RpcsOfLaterIssuesAnswerUnimplemented) {
  grpc::ClientContext context;
  v1::SolveIkResponse response;
  EXPECT_EQ(stub_->SolveIk(&context, v1::SolveIkRequest(), &response).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
}

TEST(KinematicsConfigTest, PreloadsAnArmFromTheConfigSection) {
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

}  // namespace
}  // namespace designate
