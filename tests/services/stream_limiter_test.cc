// Streams per client: the limiter's counting, and the orchestrator refusing the stream over it.
#include "services/chassis/stream_limiter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace designate::chassis {
namespace {

using ::testing::HasSubstr;

TEST(StreamLimiterTest, CountsPerClientAndInAllAndFreesWhenASlotEnds) {
  StreamLimiter limiter(/*per_client=*/2, /*total=*/3);
  std::vector<std::unique_ptr<StreamLimiter::Slot>> held;
  held.push_back(*limiter.Acquire("ipv4:10.0.0.1", "StreamFrames"));
  held.push_back(*limiter.Acquire("ipv4:10.0.0.1", "StreamFrames"));
  absl::StatusOr<std::unique_ptr<StreamLimiter::Slot>> third =
      limiter.Acquire("ipv4:10.0.0.1", "StreamFrames");
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(third.status().message(), HasSubstr("the limit of 2 per client"));
  held.push_back(*limiter.Acquire("ipv4:10.0.0.2", "Designate"));
  absl::StatusOr<std::unique_ptr<StreamLimiter::Slot>> fourth =
      limiter.Acquire("ipv4:10.0.0.3", "Designate");
  EXPECT_EQ(fourth.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(fourth.status().message(), HasSubstr("3 streams are open, the limit of 3"));
  held.erase(held.begin());  // a stream ends: its client may open another.
  EXPECT_TRUE(limiter.Acquire("ipv4:10.0.0.1", "StreamFrames").ok());
}

}  // namespace
}  // namespace designate::chassis
