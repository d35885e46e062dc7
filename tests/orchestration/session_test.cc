// The orchestrator's session policy (session_keeper.h), the arm lease (arm_lease.h) and the
// count of failed writes (write_failures.h), over hooks that count what they are asked: when a
// session is kept, started again or followed again, that concurrent callers start one session,
// that a lease is released however its holder ends, and that no failed write goes uncounted.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "libs/orchestration/arm_lease.h"
#include "libs/orchestration/session_keeper.h"
#include "libs/orchestration/write_failures.h"

namespace designate::orchestration {
namespace {

using ::testing::HasSubstr;

struct FakeSession {
  std::string hash;
  int serial = 0;
};

// The peers as the hooks see them: the gateway's hash, whether kinematics holds the arm, and the
// follower's state; counts of each call.
struct FakePeers {
  std::atomic<int> starts{0}, follows{0}, hash_calls{0};
  std::string gateway_hash = "robot-1";
  bool holds_arm = true;
  std::atomic<bool> following{false};
  absl::Status gateway = absl::OkStatus();

  SessionKeeper<FakeSession>::Hooks Hooks() {
    return {
        .hash_of = [](const FakeSession& s) { return s.hash; },
        .description_hash = [this]() -> absl::StatusOr<std::string> {
          ++hash_calls;
          if (!gateway.ok()) return gateway;
          return gateway_hash;
        },
        .holds_arm = [this](const FakeSession&) -> absl::StatusOr<bool> { return holds_arm; },
        .start = [this]() -> absl::StatusOr<std::shared_ptr<FakeSession>> {
          if (!gateway.ok()) return gateway;
          return std::make_shared<FakeSession>(FakeSession{gateway_hash, ++starts});
        },
        .following = [this] { return following.load(); },
        .follow =
            [this](std::shared_ptr<FakeSession>) {
              ++follows;
              following = true;
            },
    };
  }
};

TEST(SessionKeeperTest, KeepsTheSessionWhileTheRobotAndTheArmAreTheSame) {
  FakePeers peers;
  SessionKeeper<FakeSession> keeper(peers.Hooks());
  absl::StatusOr<std::shared_ptr<FakeSession>> first = keeper.Get();
  ASSERT_TRUE(first.ok()) << first.status();
  absl::StatusOr<std::shared_ptr<FakeSession>> again = keeper.Get();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*first, *again);
  EXPECT_EQ(peers.starts, 1);
  EXPECT_EQ(peers.follows, 1);
}

TEST(SessionKeeperTest, AnotherRobotOrALostArmStartsAnew) {
  FakePeers peers;
  SessionKeeper<FakeSession> keeper(peers.Hooks());
  ASSERT_TRUE(keeper.Get().ok());
  peers.gateway_hash = "robot-2";  // another description.
  absl::StatusOr<std::shared_ptr<FakeSession>> other = keeper.Get();
  ASSERT_TRUE(other.ok());
  EXPECT_EQ((*other)->hash, "robot-2");
  EXPECT_EQ(peers.starts, 2);
  peers.holds_arm = false;  // kinematics restarted.
  absl::StatusOr<std::shared_ptr<FakeSession>> reloaded = keeper.Get();
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ((*reloaded)->serial, 3);
  EXPECT_EQ(peers.follows, 3);  // each new session is followed.
}

TEST(SessionKeeperTest, AStoppedFollowerIsFollowedAgainWithTheSameSession) {
  FakePeers peers;
  SessionKeeper<FakeSession> keeper(peers.Hooks());
  ASSERT_TRUE(keeper.Get().ok());
  peers.following = false;  // the gateway restarted: its state stream ended.
  ASSERT_TRUE(keeper.Get().ok());
  EXPECT_EQ(peers.starts, 1);
  EXPECT_EQ(peers.follows, 2);
}

TEST(SessionKeeperTest, ErrorsComeBackAndDropOrShutdownForget) {
  FakePeers peers;
  SessionKeeper<FakeSession> keeper(peers.Hooks());
  ASSERT_TRUE(keeper.Get().ok());
  peers.gateway = absl::UnavailableError("gateway: down");
  EXPECT_EQ(keeper.Get().status().code(), absl::StatusCode::kUnavailable);
  peers.gateway = absl::OkStatus();
  keeper.Drop();
  ASSERT_TRUE(keeper.Get().ok());
  EXPECT_EQ(peers.starts, 2);
  keeper.Shutdown();
  EXPECT_THAT(keeper.Get().status().message(), HasSubstr("shutting down"));
  EXPECT_EQ(peers.starts, 2);
}

// Callers that find the session stale at once start one new session between them.
TEST(SessionKeeperTest, ConcurrentCallersStartOneSession) {
  FakePeers peers;
  SessionKeeper<FakeSession> keeper(peers.Hooks());
  ASSERT_TRUE(keeper.Get().ok());
  peers.gateway_hash = "robot-2";
  std::vector<std::thread> callers;
  std::vector<std::shared_ptr<FakeSession>> got(8);
  for (size_t i = 0; i < got.size(); ++i) {
    callers.emplace_back([&, i] { got[i] = *keeper.Get(); });
  }
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(peers.starts, 2);
  for (const auto& session : got) EXPECT_EQ(session, got[0]);
}

TEST(ArmLeasesTest, OneHolderAtATimeAndReleasedAtScopeEnd) {
  std::vector<std::string> changes;
  ArmLeases leases([&](const std::string& holder) { changes.push_back(holder); });
  {
    absl::StatusOr<ArmLeases::Lease> a = leases.Take("ocu-a");
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(leases.holder(), "ocu-a");
    absl::StatusOr<ArmLeases::Lease> b = leases.Take("ocu-b");
    EXPECT_EQ(b.status().code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(b.status().message(), HasSubstr("held by client 'ocu-a'"));
    // The same client in a second designation waits its turn too.
    EXPECT_FALSE(leases.Take("ocu-a").ok());
    ArmLeases::Lease moved = *std::move(a);  // a moved-from lease releases nothing.
    EXPECT_EQ(leases.holder(), "ocu-a");
  }
  EXPECT_EQ(leases.holder(), "");
  EXPECT_TRUE(leases.Take("ocu-b").ok());
  EXPECT_EQ(changes, (std::vector<std::string>{"ocu-a", "", "ocu-b", ""}));
  EXPECT_EQ(leases.Take("").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(WriteFailuresTest, CountsEveryFailureAndLogsAtPowersOfTen) {
  std::vector<int64_t> logged;
  WriteFailures failures(
      [&](absl::string_view, const absl::Status&, int64_t count) { logged.push_back(count); });
  failures.Record("audit_write_failures", absl::OkStatus(), 1);  // a success counts nothing.
  EXPECT_TRUE(failures.Get().counts.empty());
  for (int i = 1; i <= 120; ++i) {
    failures.Record("audit_write_failures", absl::UnavailableError("disk full"), i);
  }
  failures.Record("joint_history_rejected", absl::InvalidArgumentError("NaN"), 500);
  const WriteFailures::Snapshot got = failures.Get();
  EXPECT_EQ(got.counts.at("audit_write_failures"), 120);
  EXPECT_EQ(got.counts.at("joint_history_rejected"), 1);
  EXPECT_EQ(got.last_error, "joint_history_rejected: NaN");
  EXPECT_EQ(got.last_error_stamp_ns, 500);
  EXPECT_EQ(logged, (std::vector<int64_t>{1, 10, 100, 1}));
}

}  // namespace
}  // namespace designate::orchestration
