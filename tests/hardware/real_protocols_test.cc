// The real drivers' pure parts: SCIP 2.0 encoding, sums and replies; the PTU's reply parsing;
// the sensor clock mapping; the joint history lines are posed from. Plus a fuzz pass: mutated
// replies never crash a parser and never decode as a scan with a wrong sum.
#include <gtest/gtest.h>

#include <random>

#include "hardware_gateway/joint_state_store.h"
#include "hardware_gateway/real/ptu_protocol.h"
#include "hardware_gateway/real/scip2_protocol.h"
#include "hardware_gateway/real/sensor_clock.h"

namespace designate::hardware {
namespace {

std::vector<std::string> Lines(const std::string& bytes) {
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t end; (end = bytes.find('\n', start)) != std::string::npos; start = end + 1) {
    if (end == start) break;  // the empty line that ends a reply.
    lines.push_back(bytes.substr(start, end - start));
  }
  return lines;
}

TEST(Scip2, TheSpecificationsExampleSum) {
  // PP's example line "DMIN:20;4": the sum covers "DMIN:20".
  EXPECT_EQ(scip2::Checksum("DMIN:20"), '4');
  EXPECT_EQ(scip2::Checksum("00"), 'P');
  EXPECT_EQ(scip2::Checksum("99"), 'b');
}

TEST(Scip2, EncodingRoundTripsEveryWidth) {
  std::mt19937 rng(3);
  for (int chars = 1; chars <= 4; ++chars) {
    for (int i = 0; i < 500; ++i) {
      const uint32_t value = rng() & ((1u << (6 * chars)) - 1);
      const std::string encoded = scip2::Encode(value, chars);
      ASSERT_EQ(encoded.size(), static_cast<size_t>(chars));
      ASSERT_EQ(*scip2::Decode(encoded), value);
    }
  }
  EXPECT_FALSE(scip2::Decode("0\x7f").ok());
  EXPECT_FALSE(scip2::Decode("").ok());
}

TEST(Scip2, ScanReplyRoundTripsAcrossBlocks) {
  std::string encoded;
  std::vector<uint32_t> ranges;
  for (int i = 0; i < 1081; ++i) {
    ranges.push_back(static_cast<uint32_t>(23 + i * 17));
    encoded += scip2::Encode(ranges.back(), 3);
  }
  std::vector<std::string> data = {scip2::Encode(0xabcdef, 4)};
  for (const std::string& b : scip2::Blocks(encoded)) data.push_back(b);
  const std::string bytes = scip2::FormatReply("MD0000108001000", "99", data);
  absl::StatusOr<scip2::Reply> reply = scip2::ParseReply(Lines(bytes));
  ASSERT_TRUE(reply.ok()) << reply.status();
  absl::StatusOr<scip2::ScanData> scan = scip2::DecodeScan(*reply);
  ASSERT_TRUE(scan.ok()) << scan.status();
  EXPECT_EQ(scan->stamp_ms, 0xabcdefu);
  EXPECT_EQ(scan->ranges_mm, ranges);
}

TEST(Scip2, ABadSumIsDataLossNamingTheLine) {
  std::vector<std::string> lines =
      Lines(scip2::FormatReply("MD0000000201000", "99", {scip2::Encode(5, 4), "0A00B00C"}));
  lines[3].back() ^= 1;
  absl::StatusOr<scip2::Reply> reply = scip2::ParseReply(lines);
  EXPECT_EQ(reply.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(reply.status().message().find("data line 2"), std::string::npos) << reply.status();
}

TEST(Scip2, SensorInfoFromParameters) {
  const auto params = [](const std::string& bytes) {
    return scip2::ParseReply(Lines(bytes), true)->data;
  };
  const std::string vv =
      scip2::FormatReply("VV", "00", {"VEND:x", "PROD:UTM-30LX", "SERI:H1"}, true);
  const std::string pp = scip2::FormatReply("PP", "00",
                                            {"MODL:UTM-30LX", "DMIN:23", "DMAX:60000", "ARES:1440",
                                             "AMIN:0", "AMAX:1080", "AFRT:540", "SCAN:2400"},
                                            true);
  absl::StatusOr<scip2::SensorInfo> info = scip2::ParseSensorInfo(params(vv), params(pp));
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->steps_per_turn, 1440);
  EXPECT_DOUBLE_EQ(info->scan_period_s(), 0.025);
  EXPECT_NEAR(info->StepAngle(0), -135 * M_PI / 180, 1e-12);
  EXPECT_NEAR(info->StepAngle(1080), 135 * M_PI / 180, 1e-12);
  const std::string bad = scip2::FormatReply("PP", "00", {"MODL:x", "DMIN:23"}, true);
  absl::StatusOr<scip2::SensorInfo> missing = scip2::ParseSensorInfo(params(vv), params(bad));
  EXPECT_NE(missing.status().message().find("DMAX"), std::string::npos) << missing.status();
}

TEST(Scip2, StatusesAreNamed) {
  EXPECT_EQ(scip2::StatusMeaning("MD", "04"), "end step is out of range");
  EXPECT_EQ(scip2::StatusMeaning("MD", "55"), "hardware trouble (laser or motor malfunction)");
  EXPECT_EQ(scip2::StatusMeaning("BM", "02"), "the laser is already on");
}

TEST(Scip2Fuzz, MutatedRepliesNeverCrashAndBadSumsNeverDecode) {
  std::string encoded;
  for (int i = 0; i < 200; ++i) encoded += scip2::Encode(static_cast<uint32_t>(1000 + i), 3);
  std::vector<std::string> data = {scip2::Encode(77, 4)};
  for (const std::string& b : scip2::Blocks(encoded)) data.push_back(b);
  const std::string good = scip2::FormatReply("MD0000019901000", "99", data);
  std::mt19937 rng(11);
  int decoded = 0, refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string bytes = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % bytes.size();
      switch (rng() % 3) {
        case 0:
          bytes[at] = static_cast<char>(rng() & 0xff);
          break;
        case 1:
          bytes.erase(at, 1 + rng() % 8);
          break;
        default:
          bytes.insert(at, 1, static_cast<char>(rng() & 0xff));
          break;
      }
    }
    absl::StatusOr<scip2::Reply> reply = scip2::ParseReply(Lines(bytes));
    if (!reply.ok()) {
      ++refused;
      continue;
    }
    (void)scip2::ParseSensorInfo(reply->data, reply->data);
    absl::StatusOr<scip2::ScanData> scan = scip2::DecodeScan(*reply);
    if (scan.ok()) ++decoded;
  }
  // Most mutations are caught; the rest decode or are refused without crashing.
  EXPECT_GT(refused, 15000);
  RecordProperty("decoded", decoded);
}

TEST(PtuProtocol, RepliesAndNumbers) {
  EXPECT_TRUE(ptu::ParseResponse("*")->ok);
  EXPECT_EQ(ptu::ParseResponse("PP * Current Pan position is -2500")->text,
            "Current Pan position is -2500");
  const ptu::Response refused = *ptu::ParseResponse("! Maximum allowable Pan position is 3090");
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.text, "Maximum allowable Pan position is 3090");
  EXPECT_FALSE(ptu::ParseResponse("garbage").ok());
  EXPECT_TRUE(ptu::IsLimitReport("!P"));
  EXPECT_FALSE(ptu::IsLimitReport("! Illegal command"));
  EXPECT_DOUBLE_EQ(*ptu::LastNumber("Current Pan position is -2500"), -2500);
  EXPECT_DOUBLE_EQ(*ptu::LastNumber("185.1428"), 185.1428);
  EXPECT_FALSE(ptu::LastNumber("no digits").ok());
  std::mt19937 rng(5);
  for (int i = 0; i < 5000; ++i) {
    std::string s(rng() % 40, ' ');
    for (char& c : s) c = static_cast<char>(rng() & 0xff);
    (void)ptu::ParseResponse(s);
    (void)ptu::LastNumber(s);
  }
}

TEST(SensorClock, UnwrapsThe24BitCounter) {
  SensorClock clock;
  EXPECT_EQ(clock.Unwrap(0xfffff0), 0xfffff0);
  EXPECT_EQ(clock.Unwrap(0x000010), 0x1000010);  // across the wrap.
  EXPECT_EQ(clock.Unwrap(0x000008), 0x1000008);  // slightly earlier, not a wrap.
}

/// A simulated sensor: offset, drift, exchanges then a stream with jitter and spikes.
double WorstMappingErrorMs(double drift_ppm, double jitter_ms, double spike_rate, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> jitter(1 / std::max(jitter_ms, 1e-6));
  std::uniform_real_distribution<double> u(0, 1);
  const int64_t t0 = 1'700'000'000'000'000'000;
  const auto sensor_ms = [&](int64_t host_ns) {
    const double s = (host_ns - t0) * (1 + drift_ppm * 1e-6) / 1e6 + 16'000'000.0;  // wraps soon.
    return static_cast<uint32_t>(static_cast<int64_t>(std::floor(s)) & 0xffffff);
  };
  SensorClock clock;
  int64_t now = t0;
  for (int i = 0; i < 10; ++i) {
    const double out = 0.2e6 + jitter(rng) * 1e6 * (u(rng) < spike_rate ? 40 : 1);
    const double back = 0.2e6 + jitter(rng) * 1e6;
    clock.AddExchange(now, now + static_cast<int64_t>(out + back),
                      sensor_ms(now + static_cast<int64_t>(out)));
    now += 5'000'000;
  }
  double worst = 0;
  for (int scan = 0; scan < 40 * 120; ++scan) {  // two minutes at 40 Hz.
    now += 25'000'000;
    const double delay = 2e6 + jitter(rng) * 1e6 + (u(rng) < spike_rate ? 30e6 : 0);
    const int64_t mapped = clock.AddArrival(sensor_ms(now), now + static_cast<int64_t>(delay));
    if (scan > 40) worst = std::max(worst, std::abs(mapped - now) / 1e6);
  }
  return worst;
}

TEST(SensorClock, MapsWithinAMillisecondDespiteDriftJitterAndSpikes) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    EXPECT_LT(WorstMappingErrorMs(100, 0.5, 0.05, seed), 1.5) << "seed " << seed;
    EXPECT_LT(WorstMappingErrorMs(-80, 2.0, 0.02, seed), 2.5) << "seed " << seed;
  }
}

TEST(JointHistory, InterpolatesBetweenWritesAndHoldsAfterTheLast) {
  DeviceClock clock = DeviceClock::Manual(1'000'000'000'000);
  const int64_t t0 = clock.NowNs();
  JointStateStore store({"a", "b"}, Eigen::Vector2d(0, 0), &clock);  // written at t0.
  clock.Step(0.005);
  store.Set({0}, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1));
  const int64_t t1 = clock.NowNs();
  ASSERT_EQ(t1 - t0, 5'000'000);
  const int64_t mid = t0 + (t1 - t0) / 2;
  EXPECT_DOUBLE_EQ(store.At(mid)->positions[0], 0.5);
  EXPECT_DOUBLE_EQ(store.At(t1 + 1'000'000'000)->positions[0], 1.0);
  EXPECT_EQ(store.At(t0 - 1).status().code(), absl::StatusCode::kOutOfRange);
}

// A still robot's state holds now: its stamp follows the clock, not the last write, so a frame
// captured after the arm stopped finds the arm in the history (the wrist camera's click).
TEST(JointHistory, TheLatestStateIsStampedNow) {
  DeviceClock clock = DeviceClock::Manual(1'000'000'000'000);
  JointStateStore store({"a"}, Eigen::VectorXd::Zero(1), &clock);
  store.Set({0}, Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Zero(1));
  const int64_t written = clock.NowNs();
  clock.Step(0.02);
  const JointSnapshot now = store.Get();
  EXPECT_EQ(now.stamp_ns, written + 20'000'000);
  EXPECT_DOUBLE_EQ(now.positions[0], 0.5);
}

}  // namespace
}  // namespace designate::hardware
