#include "hardware_gateway/emulators/hokuyo_emulator.h"

#include <chrono>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "hardware_gateway/emulators/emulator_server.h"
#include "hardware_gateway/real/byte_stream.h"
#include "hardware_gateway/real/reconnect.h"
#include "hardware_gateway/real/scip2_protocol.h"

namespace designate::hardware::emulator {
namespace {

using Steady = std::chrono::steady_clock;

int64_t HostNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::string HokuyoEmulator::ParseRequest(const std::string& command, Request* r) const {
  const std::string body = command.substr(0, command.find(';'));
  r->tag = command.size() > body.size() ? command.substr(body.size()) : "";
  const auto field = [&](size_t at, size_t n, int* out) {
    return at + n <= body.size() && absl::SimpleAtoi(body.substr(at, n), out) && *out >= 0;
  };
  if (!field(2, 4, &r->first)) return "01";
  if (!field(6, 4, &r->last)) return "02";
  if (!field(10, 2, &r->cluster)) return "03";
  if (!field(12, 1, &r->interval)) return "06";
  if (!field(13, 2, &r->remaining)) return "07";
  if (r->last > spec_.amax) return "04";
  if (r->last < r->first) return "05";
  r->cluster = std::max(1, r->cluster);
  r->intensity = command[1] == 'E';
  r->request = body.substr(0, 13);
  return "00";
}

HokuyoEmulator::HokuyoEmulator(HokuyoSpec spec, HokuyoClock clock, ShapeSet world, PoseSource pose,
                               uint64_t seed)
    : spec_(std::move(spec)),
      clock_(clock),
      world_(std::move(world)),
      pose_(std::move(pose)),
      epoch_ns_(HostNowNs()),
      rng_(seed) {}

void HokuyoEmulator::SetFaults(const HokuyoFaults& faults) {
  MutexLock lock(&mutex_);
  faults_ = faults;
}

std::deque<HokuyoEmulator::TrueStamp> HokuyoEmulator::true_stamps() const {
  MutexLock lock(&mutex_);
  return true_stamps_;
}

uint32_t HokuyoEmulator::SensorMs(int64_t host_ns) const {
  const double since = static_cast<double>(host_ns - epoch_ns_) * (1 + clock_.drift_ppm * 1e-6);
  const double ms = std::floor((since + clock_.offset_s * 1e9) / 1e6);
  return static_cast<uint32_t>(static_cast<int64_t>(ms) & 0xffffff);
}

double HokuyoEmulator::DelayMs() {
  MutexLock lock(&mutex_);
  double d = clock_.latency_ms;
  if (clock_.jitter_ms > 0) d += std::exponential_distribution<double>(1 / clock_.jitter_ms)(rng_);
  if (std::uniform_real_distribution<double>(0, 1)(rng_) < clock_.spike_rate) d += clock_.spike_ms;
  return d;
}

std::string HokuyoEmulator::Reply(const std::string& command, std::optional<Request>* started,
                                  bool* stopped) {
  using scip2::FormatReply;
  const std::string code = command.substr(0, 2);
  MutexLock lock(&mutex_);
  if (command == "SCIP2.0") return FormatReply(command, "00", {});
  if (code == "VV") {
    return FormatReply(command, "00",
                       {"VEND:designate SCIP 2.0 emulator", absl::StrCat("PROD:", spec_.model),
                        "FIRM:emulated", "PROT:SCIP 2.0", absl::StrCat("SERI:", spec_.serial)},
                       true);
  }
  if (code == "PP") {
    return FormatReply(command, "00",
                       {absl::StrCat("MODL:", spec_.model), absl::StrCat("DMIN:", spec_.dmin_mm),
                        absl::StrCat("DMAX:", spec_.dmax_mm), absl::StrCat("ARES:", spec_.ares),
                        absl::StrCat("AMIN:", spec_.amin), absl::StrCat("AMAX:", spec_.amax),
                        absl::StrCat("AFRT:", spec_.afrt), absl::StrCat("SCAN:", spec_.rpm)},
                       true);
  }
  if (code == "II") {
    return FormatReply(
        command, "00",
        {absl::StrCat("MODL:", spec_.model), absl::StrCat("LASR:", laser_on_ ? "ON" : "OFF"),
         absl::StrCat("SCSP:", spec_.rpm), "MESM:Measuring by Normal Mode",
         "SBPS:Ethernet 100 [Mbps]", "STAT:Sensor works well."},
        true);
  }
  if (code == "BM") {
    const bool was = laser_on_;
    laser_on_ = true;
    return FormatReply(command, was ? "02" : "00", {});
  }
  if (code == "QT" || code == "RS") {
    laser_on_ = false;
    time_mode_ = false;
    *stopped = true;
    return FormatReply(command, "00", {});
  }
  if (code == "TM" && command.size() >= 3) {
    if (command[2] == '0') {
      time_mode_ = true;
      return FormatReply(command, "00", {});
    }
    if (command[2] == '1') {
      if (!time_mode_) return FormatReply(command, "03", {});
      return FormatReply(command, "00", {scip2::Encode(SensorMs(HostNowNs()), 4)});
    }
    if (command[2] == '2') {
      time_mode_ = false;
      return FormatReply(command, "00", {});
    }
    return FormatReply(command, "01", {});
  }
  if (code == "MD" || code == "ME") {
    Request r;
    const std::string status = ParseRequest(command, &r);
    if (status == "00") {
      laser_on_ = true;
      *started = r;
    }
    return FormatReply(command, status, {});
  }
  return FormatReply(command, "0E", {});
}

std::string HokuyoEmulator::ScanMessage(const Request& m, const std::string& echo, int64_t host_ns,
                                        uint32_t* raw_ms) {
  const Eigen::Isometry3d X_WS = pose_(host_ns);
  std::string encoded;
  std::normal_distribution<double> noise(0, spec_.noise_sigma_m);
  for (int k = m.first; k <= m.last; k += m.cluster) {
    const double a = (k - spec_.afrt) * 2 * M_PI / spec_.ares;
    const Eigen::Vector3d d_W = X_WS.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    uint32_t mm = 1;  // "no return": below DMIN, an error code.
    if (const std::optional<RayHit> hit =
            world_.Cast(X_WS.translation(), d_W, 1e-3, spec_.dmax_mm * 1e-3)) {
      double r;
      {
        MutexLock lock(&mutex_);
        r = hit->distance + noise(rng_);
      }
      mm = static_cast<uint32_t>(std::clamp(std::lround(r * 1000), static_cast<long>(spec_.dmin_mm),
                                            static_cast<long>(spec_.dmax_mm)));
    }
    encoded += scip2::Encode(mm, 3);
    if (m.intensity) encoded += scip2::Encode(1000, 3);
  }
  *raw_ms = SensorMs(host_ns);
  std::vector<std::string> lines = {scip2::Encode(*raw_ms, 4)};
  for (std::string& block : scip2::Blocks(encoded)) lines.push_back(std::move(block));
  return scip2::FormatReply(echo, "99", lines);
}

std::optional<std::string> HokuyoEmulator::NextScan(const Request& r, int remaining) {
  HokuyoFaults faults;
  double u_garbage, u_sum;
  {
    MutexLock lock(&mutex_);
    faults = faults_;
    u_garbage = std::uniform_real_distribution<double>(0, 1)(rng_);
    u_sum = std::uniform_real_distribution<double>(0, 1)(rng_);
  }
  if (faults.stall) return std::nullopt;
  const std::string echo =
      absl::StrCat(r.request, remaining > 0 ? absl::StrFormat("%02d", remaining - 1) : "00", r.tag);
  if (!faults.error_status.empty()) return scip2::FormatReply(echo, faults.error_status, {});
  if (u_garbage < faults.garbage_rate) {
    MutexLock lock(&mutex_);
    std::string garbage(std::uniform_int_distribution<size_t>(1, 300)(rng_), '\0');
    for (char& ch : garbage)
      ch = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng_));
    return garbage + "\n\n";
  }
  const int64_t host_ns = HostNowNs();
  uint32_t raw = 0;
  std::string message = ScanMessage(r, echo, host_ns, &raw);
  if (u_sum < faults.checksum_error_rate) {
    // The first data block's sum: the line after the stamp's.
    std::vector<std::string> lines = absl::StrSplit(message, '\n');
    if (lines.size() > 4 && !lines[3].empty()) lines[3].back() ^= 1;
    message = absl::StrJoin(lines, "\n");
  }
  MutexLock lock(&mutex_);
  true_stamps_.push_back({host_ns, raw});
  while (true_stamps_.size() > 4000) true_stamps_.pop_front();
  return message;
}

bool HokuyoEmulator::DropNow(int64_t session_scans) {
  MutexLock lock(&mutex_);
  if (faults_.drop_after_scans < 0 || session_scans < faults_.drop_after_scans) return false;
  faults_.drop_after_scans = -1;  // once.
  return true;
}

void HokuyoEmulator::Serve(int fd, const std::atomic<bool>& stop) {
  std::string input;
  std::optional<Request> running;  // the measurement being streamed.
  int remaining = 0;
  int64_t session_scans = 0;
  Steady::time_point next_scan = Steady::now();
  const auto scan_period = [&](const Request& r) {
    return SteadySeconds(60.0 / spec_.rpm * (r.interval + 1));
  };
  std::deque<std::pair<Steady::time_point, std::string>> outgoing;
  Steady::time_point last_send = Steady::now();
  const auto queue = [&](Steady::time_point at, std::string bytes) {
    at = std::max(at, last_send);  // one byte stream: messages never overtake each other.
    last_send = at;
    outgoing.emplace_back(at, std::move(bytes));
  };
  while (!stop) {
    Steady::time_point wake = Steady::now() + std::chrono::milliseconds(20);
    if (running) wake = std::min(wake, next_scan);
    if (!outgoing.empty()) wake = std::min(wake, outgoing.front().first);
    const int wait_ms = static_cast<int>(std::max<int64_t>(
        0, std::chrono::duration_cast<std::chrono::milliseconds>(wake - Steady::now()).count()));
    if (!ReadSome(fd, wait_ms, &input)) return;
    for (size_t end; (end = input.find_first_of("\r\n")) != std::string::npos;) {
      const std::string command = input.substr(0, end);
      input.erase(0, end + 1);
      if (command.empty()) continue;
      std::optional<Request> started;
      bool stopped = false;
      queue(Steady::now(), Reply(command, &started, &stopped));
      if (stopped) running.reset();
      if (started) {
        running = started;
        remaining = started->remaining;
        next_scan = Steady::now() + scan_period(*started);
      }
    }
    if (input.size() > 4096) input.clear();
    if (running && Steady::now() >= next_scan) {
      next_scan += scan_period(*running);
      if (std::optional<std::string> message = NextScan(*running, remaining)) {
        queue(Steady::now() + SteadySeconds(DelayMs() * 1e-3), *std::move(message));
        ++scans_sent_;
        if (DropNow(++session_scans)) return;
        if (remaining > 0 && --remaining == 0) running.reset();
      }
    }
    while (!outgoing.empty() && outgoing.front().first <= Steady::now()) {
      if (!WriteAll(fd, outgoing.front().second).ok()) return;
      outgoing.pop_front();
    }
  }
}

}  // namespace designate::hardware::emulator
