// Stop means stop, in every stage: a Stop (or the designating client going away) ends a
// designation CANCELLED while it waits on a peer, not when the peer happens to answer.
//   - PLAN: the kinematics peer is a stand-in whose PlanPath never answers on its own (it waits
//     for its call to be cancelled), so the designation can only end through the cancellation
//     reaching that call.
//   - SCAN: the lidar sweeps in real time (seconds); a Stop mid-sweep ends it.
// The time from the Stop to the designation's end is printed (the goal is 0.2 s); the tests
// assert the code and that it ended, never a time.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "designate/v1/kinematics.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "tests/services/in_process_stack.h"
#include "tests/services/sim_truth.h"
#include "tests/support/wait.h"

namespace designate {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// Kinematics that forwards every call to the real service but PlanPath, which holds its call
// until the caller cancels it (or a minute passes, so that a broken test still ends).
class PlanningNeverEnds final : public v1::Kinematics::Service {
 public:
  explicit PlanningNeverEnds(std::shared_ptr<grpc::Channel> real)
      : real_(v1::Kinematics::NewStub(std::move(real))) {}

  grpc::Status LoadRobot(grpc::ServerContext* context, const v1::LoadRobotRequest* request,
                         v1::LoadRobotResponse* response) override {
    return Forward(context, &v1::Kinematics::Stub::LoadRobot, *request, response);
  }
  grpc::Status GetWorkspace(grpc::ServerContext* context, const v1::GetWorkspaceRequest* request,
                            v1::Workspace* response) override {
    return Forward(context, &v1::Kinematics::Stub::GetWorkspace, *request, response);
  }
  grpc::Status ComputeGoalPose(grpc::ServerContext* context,
                               const v1::ComputeGoalPoseRequest* request,
                               v1::ComputeGoalPoseResponse* response) override {
    return Forward(context, &v1::Kinematics::Stub::ComputeGoalPose, *request, response);
  }
  grpc::Status SolveIk(grpc::ServerContext* context, const v1::SolveIkRequest* request,
                       v1::SolveIkResponse* response) override {
    return Forward(context, &v1::Kinematics::Stub::SolveIk, *request, response);
  }
  grpc::Status CheckPath(grpc::ServerContext* context, const v1::CheckPathRequest* request,
                         v1::CheckPathResponse* response) override {
    return Forward(context, &v1::Kinematics::Stub::CheckPath, *request, response);
  }
  grpc::Status PlanPath(grpc::ServerContext* context, const v1::PlanPathRequest*,
                        v1::PlanPathResponse*) override {
    {
      std::lock_guard lock(mutex_);
      planning_ = true;
    }
    entered_.notify_all();
    const auto give_up = Clock::now() + std::chrono::minutes(1);
    while (!context->IsCancelled() && Clock::now() < give_up) {
      std::unique_lock lock(mutex_);
      entered_.wait_for(lock, std::chrono::milliseconds(1));  // polls the cancellation.
    }
    {
      std::lock_guard lock(mutex_);
      cancelled_seen_ = context->IsCancelled();
    }
    entered_.notify_all();
    return grpc::Status(grpc::StatusCode::CANCELLED, "the stand-in's planning was cancelled");
  }

  /// Waits until a PlanPath call has begun; false after `within`.
  bool AwaitPlanning(std::chrono::seconds within) {
    std::unique_lock lock(mutex_);
    return entered_.wait_for(lock, within, [this] { return planning_; });
  }
  /// Waits until the PlanPath call saw its cancellation; false after `within`.
  bool AwaitCancelled(std::chrono::seconds within) {
    std::unique_lock lock(mutex_);
    return entered_.wait_for(lock, within, [this] { return cancelled_seen_; });
  }

 private:
  template <typename Request, typename Response>
  grpc::Status Forward(grpc::ServerContext* context,
                       grpc::Status (v1::Kinematics::Stub::*call)(grpc::ClientContext*,
                                                                  const Request&, Response*),
                       const Request& request, Response* response) {
    grpc::ClientContext forwarded;
    forwarded.set_deadline(context->deadline());
    return (real_.get()->*call)(&forwarded, request, response);
  }

  std::unique_ptr<v1::Kinematics::Stub> real_;
  std::mutex mutex_;
  std::condition_variable entered_;
  bool planning_ = false;
  bool cancelled_seen_ = false;
};

class StopTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (designation_.joinable()) {  // a failed assertion left it running.
      context_.TryCancel();
      designation_.join();
    }
    if (stand_in_ != nullptr && server_ != nullptr) peers_.SetAll(server_->InProcessChannel());
  }

  // Points the orchestrator's kinematics peer at a PlanningNeverEnds that forwards the rest to
  // the real service; `planner` is the stand-in, owned by its server.
  void StartStandInPlanner(PlanningNeverEnds** planner) {
    auto owned = std::make_unique<PlanningNeverEnds>(server_->InProcessChannel());
    *planner = owned.get();
    std::vector<chassis::NamedService> services;
    services.push_back({.full_name = "designate.v1.Kinematics", .service = std::move(owned)});
    absl::StatusOr<std::unique_ptr<chassis::RunningServer>> started =
        chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    ASSERT_TRUE(started.ok()) << started.status();
    stand_in_ = *std::move(started);
    peers_.Set(chassis::Peer::kKinematics, stand_in_->InProcessChannel());
  }
  void Start(const std::string& gateway_keys) {
    chassis::ChassisConfig config;
    config.document = YAML::Load("{hardware_gateway: {" + gateway_keys +
                                 "}, orchestrator: {audit_db: ':memory:', plan_time_s: 50}}");
    server_ = testing::StartFourServices(config, &peers_);
    stub_ = v1::Orchestrator::NewStub(server_->InProcessChannel());
    gateway_ = v1::HardwareGateway::NewStub(server_->InProcessChannel());
    model_ = testing::DescribedModel(*gateway_);
  }

  // Plans a click on the red box in a thread of its own; `on_event` sees every event.
  void DesignateInBackground(const std::function<void(const v1::DesignateEvent&)>& on_event) {
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    *request.mutable_pixel() =
        testing::ClickOn(*gateway_, *model_, Eigen::Vector3d(1.05, 0.35, 0.12)).pixel;
    request.set_client_id("ocu-1");
    designation_ = std::thread([this, request, on_event] {
      auto reader = stub_->Designate(&context_, request);
      v1::DesignateEvent event;
      while (reader->Read(&event)) on_event(event);
      status_ = reader->Finish();
      ended_ = Clock::now();
    });
  }

  // Sends Stop from another client; the time it was sent.
  Clock::time_point SendStop() {
    grpc::ClientContext stop_context;
    v1::StopRequest stop;
    stop.set_client_id("ocu-2");
    v1::StopResponse stopped;
    const Clock::time_point sent = Clock::now();
    EXPECT_TRUE(stub_->Stop(&stop_context, stop, &stopped).ok());
    return sent;
  }

  void ExpectCancelledAfter(Clock::time_point stop_sent, const char* stage) {
    designation_.join();
    EXPECT_EQ(status_.error_code(), grpc::StatusCode::CANCELLED) << status_.error_message();
    EXPECT_THAT(status_.error_message(), HasSubstr(stage));
    EXPECT_THAT(status_.error_message(), HasSubstr("Stop"));
    std::printf("[ measured ] Stop during %s to CANCELLED: %.3f s (goal 0.2 s)\n", stage,
                std::chrono::duration<double>(ended_ - stop_sent).count());
  }

  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<chassis::RunningServer> stand_in_;  // the stand-in planner's, when started.
  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<robot_model::RobotModel> model_;
  grpc::ClientContext context_;
  std::thread designation_;
  grpc::Status status_;
  Clock::time_point ended_;
};

TEST_F(StopTest, StopDuringPlanReachesThePlanningCall) {
  Start("time_scale: 0");
  PlanningNeverEnds* kinematics = nullptr;
  ASSERT_NO_FATAL_FAILURE(StartStandInPlanner(&kinematics));
  DesignateInBackground([](const v1::DesignateEvent&) {});
  ASSERT_TRUE(kinematics->AwaitPlanning(std::chrono::seconds(60))) << "PLAN never began";
  const Clock::time_point sent = SendStop();
  ExpectCancelledAfter(sent, "PLAN");
  EXPECT_TRUE(kinematics->AwaitCancelled(std::chrono::seconds(30)))
      << "the planning call itself was not cancelled";
}

TEST_F(StopTest, StopDuringARealTimeSweepEndsTheScan) {
  Start("time_scale: 1, variant: lidar_ptu");
  std::mutex mutex;
  std::condition_variable scanning;
  bool in_scan = false;
  DesignateInBackground([&](const v1::DesignateEvent& event) {
    if (event.stage() != v1::AIM) return;  // AIM's last event: the sweep is next.
    std::lock_guard lock(mutex);
    in_scan = true;
    scanning.notify_all();
  });
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(scanning.wait_for(lock, std::chrono::seconds(60), [&] { return in_scan; }))
        << "AIM never ended";
  }
  // AIM's event comes before its own cancellation check: wait until the sweep has the tilt
  // moving away from where AIM left it, so that the Stop lands in SCAN.
  const auto tilt = [&] {
    const v1::RobotState state = testing::StateOf(*gateway_);
    for (int i = 0; i < state.joints().name_size(); ++i) {
      if (state.joints().name(i) == "ptu_tilt") return state.joints().position(i);
    }
    return 0.0;
  };
  const double aimed = tilt();
  ASSERT_TRUE(testing::WaitFor([&] { return std::abs(tilt() - aimed) > 1e-3; }))
      << "the sweep never moved the tilt";
  const Clock::time_point sent = SendStop();
  ExpectCancelledAfter(sent, "SCAN");
}

// Cancelling the designating call (an OCU gone) ends PLAN the same way, without a Stop.
TEST_F(StopTest, ACancelledCallDuringPlanEndsIt) {
  Start("time_scale: 0");
  PlanningNeverEnds* kinematics = nullptr;
  ASSERT_NO_FATAL_FAILURE(StartStandInPlanner(&kinematics));
  DesignateInBackground([](const v1::DesignateEvent&) {});
  ASSERT_TRUE(kinematics->AwaitPlanning(std::chrono::seconds(60))) << "PLAN never began";
  context_.TryCancel();
  designation_.join();
  EXPECT_EQ(status_.error_code(), grpc::StatusCode::CANCELLED) << status_.error_message();
  // The orchestrator cancels its own call to the planner once its client has gone.
  EXPECT_TRUE(kinematics->AwaitCancelled(std::chrono::seconds(30)))
      << "the planning call was left running";
}

}  // namespace
}  // namespace designate
