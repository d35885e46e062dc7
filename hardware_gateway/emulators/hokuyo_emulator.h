#pragma once

// An emulated Hokuyo range finder speaking SCIP 2.0 (hardware_gateway/real/scip2_protocol.h):
// a UTM-30LX by default (1081 steps of 0.25 deg, 40 Hz, 23 mm to 30 m). Its ranges are rays
// cast into a simulated scene from the lidar's pose at each scan's time (a pose source: fixed,
// or following a PTU emulator). Its clock is a 24-bit millisecond counter with an offset and a
// drift against the host's, and each message leaves after a latency with jitter and spikes, so
// the driver's clock mapping can be measured against the truth (true_stamps()).
// Faults on request: a connection dropped after N scans, bad sums at a rate, a stall, garbage
// lines, an error status instead of scans. Thread safe.

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <random>
#include <string>

#include "absl/base/thread_annotations.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/common/mutex.h"

namespace designate::hardware::emulator {

struct HokuyoSpec {
  std::string model = "UTM-30LX";
  std::string serial = "H0000001";
  int dmin_mm = 23, dmax_mm = 30000;
  int ares = 1440, amin = 0, amax = 1080, afrt = 540;
  int rpm = 2400;
  double noise_sigma_m = 0.01;
};

struct HokuyoClock {
  double offset_s = 1234.5;  // sensor clock minus host clock at start, before wrapping.
  double drift_ppm = 50;     // the sensor clock runs this much fast.
  double latency_ms = 2;     // from a scan's stamp to its first byte leaving.
  double jitter_ms = 0.5;    // mean of an exponential extra delay.
  double spike_rate = 0.02;  // share of messages delayed by a spike.
  double spike_ms = 30;
};

struct HokuyoFaults {
  int drop_after_scans = -1;       // once: close the connection after this many scans.
  double checksum_error_rate = 0;  // share of scans with one block's sum corrupted.
  bool stall = false;              // send nothing (connection kept) while set.
  double garbage_rate = 0;         // share of scans replaced by random bytes.
  std::string error_status;        // sent in place of "99" while set ("50": hardware trouble).
};

/// The lidar's pose in the scene's frame at a host time (ns).
using PoseSource = std::function<Eigen::Isometry3d(int64_t host_ns)>;

class HokuyoEmulator {
 public:
  HokuyoEmulator(HokuyoSpec spec, HokuyoClock clock, ShapeSet world, PoseSource pose,
                 uint64_t seed = 1);

  void Serve(int fd, const std::atomic<bool>& stop);
  void SetFaults(const HokuyoFaults& faults);
  int64_t scans_sent() const { return scans_sent_; }

  /// The host time (ns) each recent scan was taken at, with its raw 24-bit stamp.
  struct TrueStamp {
    int64_t host_ns;
    uint32_t raw_ms;
  };
  std::deque<TrueStamp> true_stamps() const;

  /// The sensor's counter at host time `host_ns` (what it stamps).
  uint32_t SensorMs(int64_t host_ns) const;

 private:
  /// A running MD/ME request, parsed once when it arrives.
  struct Request {
    bool intensity = false;
    int first = 0, last = 0, cluster = 1, interval = 0, remaining = 0;  // remaining 0: endless.
    std::string request;  // the echo without its scan count.
    std::string tag;      // ";..." as sent.
  };
  /// Parses "MDsssseeeeccsnn[;tag]": the status for a bad field (01..07), or "00".
  std::string ParseRequest(const std::string& command, Request* r) const;

  /// The reply to a command; `started` set when it starts a measurement, `stopped` when it
  /// ends one (QT, RS).
  std::string Reply(const std::string& command, std::optional<Request>* started, bool* stopped);
  /// The next scan of `r` as sent, faults applied (error status, garbage, a bad sum), the true
  /// stamp kept; nullopt while stalled.
  std::optional<std::string> NextScan(const Request& r, int remaining);
  /// The ranges now, encoded as a scan reply with `echo`.
  std::string ScanMessage(const Request& r, const std::string& echo, int64_t host_ns,
                          uint32_t* raw_ms);
  /// True once, when the session has sent the scans the drop fault allows.
  bool DropNow(int64_t session_scans);
  double DelayMs();

  const HokuyoSpec spec_;
  const HokuyoClock clock_;
  const ShapeSet world_;
  const PoseSource pose_;
  const int64_t epoch_ns_;

  mutable Mutex mutex_;
  std::mt19937_64 rng_ ABSL_GUARDED_BY(mutex_);
  HokuyoFaults faults_ ABSL_GUARDED_BY(mutex_);
  bool laser_on_ ABSL_GUARDED_BY(mutex_) = false;
  bool time_mode_ ABSL_GUARDED_BY(mutex_) = false;
  std::deque<TrueStamp> true_stamps_ ABSL_GUARDED_BY(mutex_);
  std::atomic<int64_t> scans_sent_{0};
};

}  // namespace designate::hardware::emulator
