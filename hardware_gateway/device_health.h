#pragma once

// A device's health, as GetDiagnostics reports it (in the spirit of ROS's diagnostic_msgs): its
// connection state, the rate it actually delivers at, error counters and its last error with a
// time, and the share of its recent items (scans, frames) it had to drop: a device connected and
// streaming that drops most of what it sends is not OK. Drivers keep a HealthRecorder and answer
// Health() from it.

#include <cstdint>
#include <deque>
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

/// What share of its recent items a device drops before it shows DEGRADED or DOWN
/// (docs/hardware_gateway.md, "Health").
struct DropLimits {
  int window = 100;        // the last this many items (delivered or dropped) are judged,
  int min_items = 10;      // once there are at least this many.
  double degraded = 0.05;  // dropping this share or more: DEGRADED, with the share;
  double down = 0.9;       // this share or more: DOWN.
};

/// The recent items a device delivered and dropped.
struct DropCount {
  int dropped = 0, items = 0;
  std::string last_error;  // the last drop's reason,
  int64_t last_ns = 0;     // and when (rig clock; 0: none).
  double share() const { return items == 0 ? 0.0 : static_cast<double>(dropped) / items; }
};

/// Thread safe: a driver's reader thread writes it, Health() reads it.
class HealthRecorder {
 public:
  void SetState(DeviceHealth::State state, std::string detail);
  /// One delivered item (a scan, a frame) at `stamp_ns`: updates the measured rate.
  void Tick(int64_t stamp_ns);
  void Count(const std::string& counter, int64_t by = 1);
  void Error(const std::string& what, int64_t stamp_ns, const std::string& counter = "");
  /// An item the device sent but that had to be dropped (a bad checksum, a scan that did not
  /// decode): an Error that also counts against the drop share.
  void Dropped(const std::string& what, int64_t stamp_ns, const std::string& counter);
  /// The recent items, as the state is judged from them.
  DropCount Drops() const;
  /// The state as set, unless the drop share says worse (then the detail says the share).
  DeviceHealth Snapshot() const;

  explicit HealthRecorder(DropLimits limits = {}) : limits_(limits) {}

 private:
  mutable Mutex mutex_;
  DeviceHealth health_ ABSL_GUARDED_BY(mutex_){.state = DeviceHealth::State::kDown,
                                               .detail = "not connected yet"};
  int64_t last_tick_ns_ ABSL_GUARDED_BY(mutex_) = 0;
  double mean_period_s_ ABSL_GUARDED_BY(mutex_) = 0.0;
  void Record(bool dropped) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  const DropLimits limits_;
  std::deque<bool> recent_ ABSL_GUARDED_BY(mutex_);  // true: dropped; oldest first.
  int recent_dropped_ ABSL_GUARDED_BY(mutex_) = 0;
  std::string last_drop_ ABSL_GUARDED_BY(mutex_);
  int64_t last_drop_ns_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace designate::hardware
