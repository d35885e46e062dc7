#pragma once

// A device's health, as GetDiagnostics reports it (in the spirit of ROS's diagnostic_msgs): its
// connection state, the rate it actually delivers at, error counters and its last error with a
// time. Drivers keep a HealthRecorder and answer Health() from it.

#include <cstdint>
#include <map>
#include <string>

#include "absl/base/thread_annotations.h"
#include "libs/common/mutex.h"

namespace designate::hardware {

struct DeviceHealth {
  enum class State { kOk, kDegraded, kDown };
  State state = State::kOk;
  std::string detail;    // what it is connected to, or why it is not.
  double rate_hz = 0.0;  // measured (scans, frames, control cycles); 0: not measured.
  std::map<std::string, int64_t> counters;  // checksum_errors, reconnects, timeouts, ...
  std::string last_error;
  int64_t last_error_ns = 0;  // rig clock.
};

const char* StateName(DeviceHealth::State state);

/// Thread safe: a driver's reader thread writes it, Health() reads it.
class HealthRecorder {
 public:
  void SetState(DeviceHealth::State state, std::string detail);
  /// One delivered item (a scan, a frame) at `stamp_ns`: updates the measured rate.
  void Tick(int64_t stamp_ns);
  void Count(const std::string& counter, int64_t by = 1);
  void Error(const std::string& what, int64_t stamp_ns, const std::string& counter = "");
  DeviceHealth Snapshot() const;

 private:
  mutable Mutex mutex_;
  DeviceHealth health_ ABSL_GUARDED_BY(mutex_){.state = DeviceHealth::State::kDown,
                                               .detail = "not connected yet"};
  int64_t last_tick_ns_ ABSL_GUARDED_BY(mutex_) = 0;
  double mean_period_s_ ABSL_GUARDED_BY(mutex_) = 0.0;
};

}  // namespace designate::hardware
