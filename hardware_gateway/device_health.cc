#include "hardware_gateway/device_health.h"

#include <cmath>

#include "absl/strings/str_cat.h"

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
  Record(false);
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

void HealthRecorder::Dropped(const std::string& what, int64_t stamp_ns,
                             const std::string& counter) {
  MutexLock lock(&mutex_);
  health_.last_error = what;
  health_.last_error_ns = stamp_ns;
  health_.counters[counter] += 1;
  last_drop_ = what;
  last_drop_ns_ = stamp_ns;
  Record(true);
}

void HealthRecorder::Record(bool dropped) {
  recent_.push_back(dropped);
  recent_dropped_ += dropped;
  while (static_cast<int>(recent_.size()) > limits_.window) {
    recent_dropped_ -= recent_.front();
    recent_.pop_front();
  }
}

DropCount HealthRecorder::Drops() const {
  MutexLock lock(&mutex_);
  return {.dropped = recent_dropped_,
          .items = static_cast<int>(recent_.size()),
          .last_error = last_drop_,
          .last_ns = last_drop_ns_};
}

DeviceHealth HealthRecorder::Snapshot() const {
  MutexLock lock(&mutex_);
  DeviceHealth out = health_;
  const DropCount drops{.dropped = recent_dropped_, .items = static_cast<int>(recent_.size())};
  if (out.state != DeviceHealth::State::kDown && drops.items >= limits_.min_items &&
      drops.share() >= limits_.degraded) {
    const bool down = drops.share() >= limits_.down;
    if (down || out.state == DeviceHealth::State::kOk) {
      out.state = down ? DeviceHealth::State::kDown : DeviceHealth::State::kDegraded;
      out.detail =
          absl::StrCat("dropped ", drops.dropped, " of its last ", drops.items, " (",
                       std::lround(100 * drops.share()), "%): ", last_drop_, "; ", out.detail);
    }
  }
  if (out.state == DeviceHealth::State::kDown) out.rate_hz = 0;
  return out;
}

}  // namespace designate::hardware
