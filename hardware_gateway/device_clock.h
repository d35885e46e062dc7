#pragma once

// The robot clock of a rig, with simulated devices that take time. time_scale is the wall time
// spent per second of device time: 1 runs in real time, 0.1 ten times faster, 0 instantly (tests).
// Stamps stay monotonic and consistent: the clock is the wall clock plus all device time that
// was skipped, so a 2 s sweep at time_scale 0 still stamps its lines 2 s apart.
//
// Waits by concurrent threads each skip their own share, so at time_scale < 1 overlapping
// motions advance the clock faster than they would in real time; at 1 the clock is the wall clock.
//
// Thread safe.

#include <atomic>
#include <cstdint>

namespace designate::hardware {

class DeviceClock {
 public:
  /// time_scale in [0, 1]; values outside are clamped.
  explicit DeviceClock(double time_scale = 1.0);

  double time_scale() const { return time_scale_; }

  /// Robot time, ns since the Unix epoch.
  int64_t NowNs() const;

  /// Lets `device_seconds` of device time pass: sleeps device_seconds * time_scale of wall
  /// time and skips the rest.
  void Advance(double device_seconds);

 private:
  double time_scale_;
  std::atomic<int64_t> skipped_ns_{0};
};

}  // namespace designate::hardware
