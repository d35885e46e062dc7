// Observers (#18): the watch hub's queues on their own (replay on joining, order, the filter, a
// frozen observer dropped without slowing anyone, activity only on change), then
// WatchDesignations and GetActivity over the four services: an observer that joins
// mid-designation gets its stages so far and then the rest, and sees who controls the arm.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "designate/v1/orchestrator.grpc.pb.h"
#include "services/orchestrator/watch_hub.h"
#include "tests/services/in_process_stack.h"
#include "tests/services/sim_truth.h"

namespace designate {
namespace {

using orchestrator_service::WatchHub;
using std::chrono::milliseconds;

v1::DesignateEvent EventAt(v1::Stage stage) {
  v1::DesignateEvent e;
  e.set_stage(stage);
  e.set_message(v1::Stage_Name(stage));
  return e;
}

// Everything queued now (waits briefly for each).
std::vector<v1::WatchEvent> Drain(WatchHub::Subscription& s) {
  std::vector<v1::WatchEvent> out;
  while (std::optional<v1::WatchEvent> e = s.Next(milliseconds(20))) out.push_back(*e);
  return out;
}

TEST(WatchHubTest, AnObserverJoiningMidDesignationGetsItsEventsSoFarThenTheRest) {
  WatchHub hub;
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  hub.Begin("d1", "ocu-1", request, 5);
  hub.Publish("d1", EventAt(v1::RAY));
  hub.Publish("d1", EventAt(v1::ESTIMATE));
  auto watcher = hub.Subscribe("");
  ASSERT_TRUE(watcher.ok());
  hub.Publish("d1", EventAt(v1::AIM));
  hub.End("d1", absl::OutOfRangeError("IK: no solution"));
  const std::vector<v1::WatchEvent> got = Drain(**watcher);
  ASSERT_EQ(got.size(), 7u);
  EXPECT_TRUE(got[0].has_activity() && got[0].replay());
  ASSERT_EQ(got[0].activity().running_size(), 1);
  EXPECT_EQ(got[0].activity().running(0).stage(), v1::ESTIMATE);
  EXPECT_TRUE(got[1].has_started() && got[1].replay());
  EXPECT_EQ(got[1].started().camera_id(), "mast_camera");
  EXPECT_EQ(got[2].event().stage(), v1::RAY);
  EXPECT_TRUE(got[2].replay());
  EXPECT_EQ(got[3].event().stage(), v1::ESTIMATE);
  EXPECT_EQ(got[4].event().stage(), v1::AIM);
  EXPECT_FALSE(got[4].replay()) << "live from here";
  EXPECT_EQ(got[5].finished().outcome(), "OUT_OF_RANGE");
  EXPECT_EQ(got[5].finished().message(), "IK: no solution");
  ASSERT_TRUE(got[6].has_activity()) << "the designation no longer runs";
  EXPECT_EQ(got[6].activity().running_size(), 0);
  EXPECT_EQ(got[6].activity().observers(), 1u);
}

TEST(WatchHubTest, AFilteredObserverSeesOneClientAndActivity) {
  WatchHub hub;
  auto watcher = hub.Subscribe("ocu-2");
  ASSERT_TRUE(watcher.ok());
  hub.Begin("d1", "ocu-1", {}, 1);
  hub.Publish("d1", EventAt(v1::RAY));
  hub.Begin("d2", "ocu-2", {}, 2);
  hub.Publish("d2", EventAt(v1::RAY));
  int from_one = 0, from_two = 0;
  for (const v1::WatchEvent& e : Drain(**watcher)) {
    from_one += e.client_id() == "ocu-1";
    from_two += e.client_id() == "ocu-2";
  }
  EXPECT_EQ(from_one, 0);
  EXPECT_EQ(from_two, 2);  // started and RAY.
}

TEST(WatchHubTest, AFrozenObserverIsDroppedAndNeverSlowsThePublisher) {
  WatchHub hub({.queue_limit = 100});
  auto frozen = hub.Subscribe("");  // never reads.
  auto live = hub.Subscribe("");
  ASSERT_TRUE(frozen.ok() && live.ok());
  hub.Begin("d1", "ocu-1", {}, 1);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 50; ++k) hub.Publish("d1", EventAt(v1::MOVE));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_FALSE((*frozen)->fell_behind());
  EXPECT_GE(Drain(**live).size(), 50u);  // the live one keeps up.
  for (int k = 0; k < 100; ++k) hub.Publish("d1", EventAt(v1::MOVE));
  EXPECT_TRUE((*frozen)->fell_behind());
  EXPECT_FALSE((*frozen)->Next(milliseconds(1)).has_value());
  EXPECT_FALSE((*live)->fell_behind());
  EXPECT_EQ(Drain(**live).size(), 100u);
  frozen->reset();
  EXPECT_EQ(hub.activity().observers(), 1u) << "an observer that went away is forgotten";
}

TEST(WatchHubTest, ActivityIsSentOnlyWhenItChanges) {
  WatchHub hub;
  auto watcher = hub.Subscribe("");
  ASSERT_TRUE(watcher.ok());
  EXPECT_EQ(Drain(**watcher).size(), 1u);  // the activity on joining.
  for (int k = 0; k < 10; ++k) hub.SetMotion(false, false, false, false);  // as it was.
  hub.SetController("");
  EXPECT_TRUE(Drain(**watcher).empty());
  hub.SetMotion(false, true, false, false);
  hub.SetController("ocu-1");
  const std::vector<v1::WatchEvent> got = Drain(**watcher);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[1].activity().arm_moving());
  EXPECT_EQ(got[1].activity().controlling_client(), "ocu-1");
  EXPECT_EQ(hub.activity().controlling_client(), "ocu-1");
}

TEST(WatchHubTest, ObserversAreLimited) {
  WatchHub hub({.max_observers = 2});
  auto a = hub.Subscribe(""), b = hub.Subscribe(""), c = hub.Subscribe("");
  EXPECT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(c.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(c.status().message(), ::testing::HasSubstr("the limit of 2"));
}

// Over the four services, the devices taking 0.3 of their real time: the sweep still leaves time to
// join.
class WatchServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    chassis::ChassisConfig config;
    config.document =
        YAML::Load("{hardware_gateway: {time_scale: 0.3}, orchestrator: {audit_db: ':memory:'}}");
    server_ = testing::StartFourServices(config, &peers_);
    stub_ = v1::Orchestrator::NewStub(server_->InProcessChannel());
    gateway_ = v1::HardwareGateway::NewStub(server_->InProcessChannel());
    model_ = testing::DescribedModel(*gateway_);
  }
  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> server_;
  std::unique_ptr<v1::Orchestrator::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
  std::unique_ptr<robot_model::RobotModel> model_;
};

TEST_F(WatchServiceTest, ASecondClientWatchesTheFirstOnesDesignationLive) {
  const testing::Click click = testing::ClickOn(*gateway_, *model_, {1.05, 0.35, 0.12});
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  *request.mutable_pixel() = click.pixel;
  request.set_execute(true);
  request.set_client_id("ocu-1");
  grpc::ClientContext designating;
  auto designation = stub_->Designate(&designating, request);
  v1::DesignateEvent event;
  std::vector<v1::Stage> own;
  while (designation->Read(&event)) {  // up to AIM: the sweep (about a second) is next.
    own.push_back(event.stage());
    if (event.stage() == v1::AIM) break;
  }
  ASSERT_FALSE(own.empty());
  ASSERT_EQ(own.back(), v1::AIM);

  grpc::ClientContext watching;
  auto watch = stub_->WatchDesignations(&watching, {});
  {
    grpc::ClientContext context;
    v1::Activity activity;
    ASSERT_TRUE(stub_->GetActivity(&context, {}, &activity).ok());
    EXPECT_EQ(activity.controlling_client(), "ocu-1");
    ASSERT_EQ(activity.running_size(), 1);
    EXPECT_EQ(activity.running(0).client_id(), "ocu-1");
  }
  // The first client reads the rest of its own stream meanwhile.
  std::future<grpc::Status> rest = std::async(std::launch::async, [&] {
    v1::DesignateEvent e;
    while (designation->Read(&e)) own.push_back(e.stage());
    return designation->Finish();
  });
  std::vector<v1::Stage> replayed, live;
  std::string outcome, designation_id;
  v1::WatchEvent watched;
  while (outcome.empty() && watch->Read(&watched)) {
    if (watched.has_started()) designation_id = watched.designation_id();
    if (watched.has_event())
      (watched.replay() ? replayed : live).push_back(watched.event().stage());
    if (watched.has_finished()) outcome = watched.finished().outcome();
  }
  ASSERT_TRUE(rest.get().ok());
  EXPECT_EQ(outcome, "OK");
  EXPECT_FALSE(designation_id.empty());
  ASSERT_GE(replayed.size(), 3u) << "the stages so far, replayed";
  EXPECT_EQ(std::vector<v1::Stage>(replayed.begin(), replayed.begin() + 3),
            (std::vector<v1::Stage>{v1::RAY, v1::ESTIMATE, v1::AIM}));
  std::vector<v1::Stage> all = replayed;
  all.insert(all.end(), live.begin(), live.end());
  EXPECT_EQ(all, own) << "the observer saw every stage its client did, in order";
  EXPECT_EQ(live.back(), v1::DONE);
  watching.TryCancel();
  watch->Finish();
  grpc::ClientContext context;
  v1::Activity after;
  ASSERT_TRUE(stub_->GetActivity(&context, {}, &after).ok());
  EXPECT_EQ(after.controlling_client(), "") << "the lease ends with the designation";
  EXPECT_EQ(after.running_size(), 0);
}

}  // namespace
}  // namespace designate
