#include "hardware_gateway/device_clock.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "libs/common/check.h"

namespace designate::hardware {

DeviceClock::DeviceClock(double time_scale) : time_scale_(std::clamp(time_scale, 0.0, 1.0)) {}

DeviceClock::DeviceClock(ManualTag, int64_t start_ns)
    : time_scale_(0.0), manual_(true), start_ns_(start_ns) {}

DeviceClock DeviceClock::Manual(int64_t start_ns) { return DeviceClock(ManualTag{}, start_ns); }

int64_t DeviceClock::NowNs() const {
  if (manual_) return start_ns_ + skipped_ns_.load();
  const int64_t wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  return wall + skipped_ns_.load();
}

void DeviceClock::Advance(double device_seconds) {
  if (!(device_seconds > 0)) return;
  const double wall_seconds = manual_ ? 0.0 : device_seconds * time_scale_;
  if (wall_seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wall_seconds));
  skipped_ns_ += static_cast<int64_t>((device_seconds - wall_seconds) * 1e9);
}

void DeviceClock::Step(double seconds) {
  DESIGNATE_CHECK(manual_, "Step is for a manual clock (DeviceClock::Manual)");
  if (!(seconds > 0)) return;
  skipped_ns_ += static_cast<int64_t>(seconds * 1e9);
}

}  // namespace designate::hardware
