// The perception service's implemented RPCs over a real in-process server.
#include "services/perception/perception_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "designate/v1/perception.grpc.pb.h"
#include "services/chassis/server.h"

namespace designate {
namespace {

class PerceptionServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<chassis::NamedService> services;
    services.push_back(*perception_service::BuildPerceptionService(YAML::Node(), "", nullptr));
    server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    stub_ = v1::Perception::NewStub(server_->InProcessChannel());
  }
  grpc::Status Estimate(const v1::EstimatePoiRequest& request, v1::EstimatePoiResponse* response) {
    grpc::ClientContext context;
    return stub_->EstimatePoi(&context, request, response);
  }
  static v1::EstimatePoiRequest InsideLookingDown() {
    // Camera 1 m up inside a 2 m sphere centred 0.5 m up, looking 45 deg down at the floor.
    v1::EstimatePoiRequest request;
    request.mutable_ray()->mutable_origin()->set_z(1.0);
    request.mutable_ray()->mutable_direction()->set_x(1.0);
    request.mutable_ray()->mutable_direction()->set_z(-1.0);
    request.mutable_workspace()->mutable_center()->set_z(0.5);
    request.mutable_workspace()->set_radius(2.0);
    request.mutable_ground_normal()->set_z(1.0);
    return request;
  }
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Perception::Stub> stub_;
};

TEST_F(PerceptionServiceTest, EstimatePoiHitsTheFloorFirst) {
  v1::EstimatePoiResponse response;
  grpc::Status status = Estimate(InsideLookingDown(), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.source(), v1::EstimatePoiResponse::GROUND);
  EXPECT_NEAR(response.distance_m(), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(response.poi().x(), 1.0, 1e-9);
  EXPECT_NEAR(response.poi().z(), 0.0, 1e-9);
  EXPECT_TRUE(response.segment_valid());
}

TEST_F(PerceptionServiceTest, EstimatePoiBadNumbersAreInvalidArguments) {
  v1::EstimatePoiResponse response;
  v1::EstimatePoiRequest nan = InsideLookingDown();
  nan.mutable_ray()->mutable_direction()->set_y(NAN);
  grpc::Status status = Estimate(nan, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("ray.direction"));
  v1::EstimatePoiRequest zero = InsideLookingDown();
  zero.mutable_ray()->clear_direction();
  EXPECT_EQ(Estimate(zero, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::EstimatePoiRequest no_radius = InsideLookingDown();
  no_radius.mutable_workspace()->set_radius(0);
  EXPECT_EQ(Estimate(no_radius, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace designate
