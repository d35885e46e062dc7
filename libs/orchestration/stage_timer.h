#pragma once

// Times one stage of a designation: its wall time, split into the time spent waiting on devices
// (as the devices report it) and the rest, compute. At the simulated rig's time_scale 1 a
// device's reported time and the wall time of its call agree; at time_scale 0 the call returns at
// once, so only the wall time actually spent waiting is taken out of compute. Not thread-safe;
// appends to `result` when it goes out of scope.

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "libs/orchestration/designation.h"

namespace designate::orchestration {

class StageTimer {
 public:
  using Clock = std::chrono::steady_clock;

  StageTimer(Stage stage, DesignationResult* result)
      : stage_(stage), result_(result), start_(Clock::now()) {}
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  ~StageTimer() {
    const int64_t wall_ns = Since(start_);
    result_->stage_times.push_back({.stage = stage_,
                                    .device_ns = device_ns_,
                                    .compute_ns = std::max<int64_t>(0, wall_ns - device_wall_ns_)});
  }

  /// Device time the device reported, and the wall time its call took.
  void AddDevice(int64_t device_ns, int64_t wall_ns) {
    device_ns_ += device_ns;
    device_wall_ns_ += std::min(device_ns, wall_ns);
  }

  static int64_t Since(Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count();
  }

 private:
  Stage stage_;
  DesignationResult* result_;
  Clock::time_point start_;
  int64_t device_ns_ = 0, device_wall_ns_ = 0;
};

}  // namespace designate::orchestration
