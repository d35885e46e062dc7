#include "hardware_gateway/device_health.h"

namespace designate::hardware {

const char* StateName(DeviceHealth::State state) {
  switch (state) {
    case DeviceHealth::State::kOk:
      return "ok";
    case DeviceHealth::State::kDegraded:
      return "degraded";
    case DeviceHealth::State::kDown:
      return "down";
  }
  return "unknown";
}

void HealthRecorder::SetState(DeviceHealth::State state, std::string detail) {
  MutexLock lock(&mutex_);
  health_.state = state;
  health_.detail = std::move(detail);
  if (state == DeviceHealth::State::kDown) last_tick_ns_ = 0;
}

void HealthRecorder::Tick(int64_t stamp_ns) {
  MutexLock lock(&mutex_);
  if (last_tick_ns_ > 0 && stamp_ns > last_tick_ns_) {
    const double period = (stamp_ns - last_tick_ns_) * 1e-9;
    // An exponential mean over about 20 items: steady, yet it follows a change within a second.
    mean_period_s_ = mean_period_s_ > 0 ? 0.95 * mean_period_s_ + 0.05 * period : period;
    health_.rate_hz = 1.0 / mean_period_s_;
  }
  last_tick_ns_ = stamp_ns;
}

void HealthRecorder::Count(const std::string& counter, int64_t by) {
  MutexLock lock(&mutex_);
  health_.counters[counter] += by;
}

void HealthRecorder::Error(const std::string& what, int64_t stamp_ns, const std::string& counter) {
  MutexLock lock(&mutex_);
  health_.last_error = what;
  health_.last_error_ns = stamp_ns;
  if (!counter.empty()) health_.counters[counter] += 1;
}

DeviceHealth HealthRecorder::Snapshot() const {
  MutexLock lock(&mutex_);
  DeviceHealth out = health_;
  if (out.state == DeviceHealth::State::kDown) out.rate_hz = 0;
  return out;
}

}  // namespace designate::hardware
