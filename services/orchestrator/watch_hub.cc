#include "services/orchestrator/watch_hub.h"

#include "absl/strings/str_cat.h"

namespace designate::orchestrator_service {

WatchHub::WatchHub(WatchHubOptions options) : options_(options) {}

void WatchHub::Begin(const std::string& designation_id, const std::string& client_id,
                     const v1::DesignateRequest& request, int64_t started_ns) {
  MutexLock lock(&mutex_);
  running_[designation_id] =
      Running{.client_id = client_id, .request = request, .started_ns = started_ns};
  v1::WatchEvent event;
  event.set_designation_id(designation_id);
  event.set_client_id(client_id);
  *event.mutable_started() = request;
  Broadcast(event);
  BroadcastActivity();
}

void WatchHub::Publish(const std::string& designation_id, const v1::DesignateEvent& event) {
  MutexLock lock(&mutex_);
  const auto it = running_.find(designation_id);
  if (it == running_.end()) return;
  Running& running = it->second;
  running.stage = event.stage();
  if (running.events.size() < options_.events_kept) running.events.push_back(event);
  v1::WatchEvent out;
  out.set_designation_id(designation_id);
  out.set_client_id(running.client_id);
  *out.mutable_event() = event;
  Broadcast(out);
}

void WatchHub::End(const std::string& designation_id, const absl::Status& status) {
  MutexLock lock(&mutex_);
  const auto it = running_.find(designation_id);
  if (it == running_.end()) return;
  v1::WatchEvent out;
  out.set_designation_id(designation_id);
  out.set_client_id(it->second.client_id);
  out.mutable_finished()->set_outcome(status.ok() ? "OK" : absl::StatusCodeToString(status.code()));
  out.mutable_finished()->set_message(std::string(status.message()));
  running_.erase(it);
  Broadcast(out);
  BroadcastActivity();
}

void WatchHub::SetMotion(bool stopped, bool arm_moving, bool ptu_moving, bool base_moving) {
  MutexLock lock(&mutex_);
  if (motion_.stopped() == stopped && motion_.arm_moving() == arm_moving &&
      motion_.ptu_moving() == ptu_moving && motion_.base_moving() == base_moving) {
    return;
  }
  motion_.set_stopped(stopped);
  motion_.set_arm_moving(arm_moving);
  motion_.set_ptu_moving(ptu_moving);
  motion_.set_base_moving(base_moving);
  BroadcastActivity();
}

void WatchHub::SetController(const std::string& client_id) {
  MutexLock lock(&mutex_);
  if (motion_.controlling_client() == client_id) return;
  motion_.set_controlling_client(client_id);
  BroadcastActivity();
}

v1::Activity WatchHub::activity() const {
  MutexLock lock(&mutex_);
  return ActivityLocked();
}

v1::Activity WatchHub::ActivityLocked() const {
  v1::Activity activity = motion_;
  for (const auto& [id, running] : running_) {
    v1::RunningDesignation* r = activity.add_running();
    r->set_designation_id(id);
    r->set_client_id(running.client_id);
    *r->mutable_request() = running.request;
    r->set_stage(running.stage);
    r->set_started_ns(running.started_ns);
  }
  activity.set_observers(static_cast<uint32_t>(observers_.size()));
  return activity;
}

void WatchHub::Broadcast(const v1::WatchEvent& event) {
  for (const std::shared_ptr<Observer>& observer : observers_) {
    if (observer->fell_behind) continue;
    if (!observer->client_filter.empty() && !event.client_id().empty() &&
        event.client_id() != observer->client_filter) {
      continue;
    }
    if (observer->queue.size() >= options_.queue_limit) {
      observer->fell_behind = true;
      observer->queue.clear();
    } else {
      observer->queue.push_back(event);
    }
  }
}

void WatchHub::BroadcastActivity() {
  v1::WatchEvent event;
  *event.mutable_activity() = ActivityLocked();
  Broadcast(event);
}

absl::StatusOr<std::unique_ptr<WatchHub::Subscription>> WatchHub::Subscribe(
    const std::string& client_id) {
  MutexLock lock(&mutex_);
  if (observers_.size() >= options_.max_observers) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the robot has ", observers_.size(), " observers, the limit of ", options_.max_observers));
  }
  auto observer = std::make_shared<Observer>();
  observer->client_filter = client_id;
  observers_.insert(observer);
  v1::WatchEvent first;
  *first.mutable_activity() = ActivityLocked();
  first.set_replay(true);
  observer->queue.push_back(first);
  for (const auto& [id, running] : running_) {
    if (!client_id.empty() && running.client_id != client_id) continue;
    v1::WatchEvent started;
    started.set_designation_id(id);
    started.set_client_id(running.client_id);
    started.set_replay(true);
    *started.mutable_started() = running.request;
    observer->queue.push_back(started);
    for (const v1::DesignateEvent& e : running.events) {
      v1::WatchEvent replayed = started;
      *replayed.mutable_event() = e;
      observer->queue.push_back(replayed);
    }
  }
  return std::unique_ptr<Subscription>(new Subscription(this, std::move(observer)));
}

void WatchHub::Unsubscribe(const std::shared_ptr<Observer>& observer) {
  MutexLock lock(&mutex_);
  observers_.erase(observer);
}

WatchHub::Subscription::~Subscription() { hub_->Unsubscribe(observer_); }

std::optional<v1::WatchEvent> WatchHub::Subscription::Next(std::chrono::milliseconds timeout) {
  MutexLock lock(&hub_->mutex_);
  const Observer& observer = *observer_;
  const auto queued = [&observer]() { return !observer.queue.empty() || observer.fell_behind; };
  hub_->mutex_.AwaitWithTimeout(queued, timeout);  // the hub's unlock after a Broadcast wakes it.
  if (observer_->fell_behind || observer_->queue.empty()) return std::nullopt;
  v1::WatchEvent event = std::move(observer_->queue.front());
  observer_->queue.pop_front();
  return event;
}

bool WatchHub::Subscription::fell_behind() const {
  MutexLock lock(&hub_->mutex_);
  return observer_->fell_behind;
}

}  // namespace designate::orchestrator_service
