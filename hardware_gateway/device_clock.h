#pragma once

// The robot clock of a rig, with simulated devices that take time. time_scale is the wall time
// spent per second of device time: 1 runs in real time, 0.1 ten times faster, 0 instantly (tests).
// Stamps stay monotonic and consistent: the clock is the wall clock plus all device time that
// was skipped, so a 2 s sweep at time_scale 0 still stamps its lines 2 s apart.
//
// Waits by concurrent threads each skip their own share, so at time_scale < 1 overlapping
// motions advance the clock faster than they would in real time; at 1 the clock is the wall clock.
//
// A manual clock (Manual(), for tests) does not follow the wall clock at all: it stands still
// until Step() or a device's Advance() moves it, so a test decides what time it is instead of
// sleeping and hoping (Drake's simulator tests step time by hand the same way).
//
// Thread safe.

#include <atomic>
#include <cstdint>

namespace designate::hardware {

class DeviceClock {
 public:
  /// time_scale in [0, 1]; values outside are clamped.
  explicit DeviceClock(double time_scale = 1.0);
  /// A clock that reads `start_ns` until stepped; Advance() moves it without sleeping.
  static DeviceClock Manual(int64_t start_ns);

  bool manual() const { return manual_; }

  double time_scale() const { return time_scale_; }

  /// Robot time, ns since the Unix epoch.
  int64_t NowNs() const;

  /// Lets `device_seconds` of device time pass: sleeps device_seconds * time_scale of wall
  /// time and skips the rest.
  void Advance(double device_seconds);
  /// A manual clock only: moves it on by `seconds` (> 0; others are ignored).
  void Step(double seconds);

 private:
  struct ManualTag {};
  DeviceClock(ManualTag, int64_t start_ns);

  double time_scale_;
  bool manual_ = false;
  int64_t start_ns_ = 0;  // a manual clock's reading at zero skipped time.
  std::atomic<int64_t> skipped_ns_{0};
};

}  // namespace designate::hardware
