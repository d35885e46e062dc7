#pragma once

// Observers of a robot's designations (Orchestrator.WatchDesignations): the designations in
// progress with their events so far, the robot's activity, and a bounded queue per observer.
//
// Publishers (the Designate calls, the robot-state follower) never wait on an observer: an event
// is copied into each observer's queue under the hub's lock and the call returns. An observer
// whose queue overflows (it stopped reading, or reads slower than events come) is dropped:
// fell_behind() turns true and its queue is cleared, so a frozen observer costs a bounded amount
// of memory and no designation time. Thread safe.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "designate/v1/orchestrator.pb.h"
#include "libs/common/mutex.h"

namespace designate::orchestrator_service {

struct WatchHubOptions {
  size_t queue_limit = 1024;  // events an observer may lag behind before it is dropped.
  size_t events_kept = 512;   // per designation in progress, for observers that join late.
  size_t max_observers = 64;  // WatchDesignations streams at once.
};

class WatchHub {
 public:
  explicit WatchHub(WatchHubOptions options = {});

  // ---- publishers ----
  void Begin(const std::string& designation_id, const std::string& client_id,
             const v1::DesignateRequest& request, int64_t started_ns);
  void Publish(const std::string& designation_id, const v1::DesignateEvent& event);
  void End(const std::string& designation_id, const absl::Status& status);
  /// The robot's motion; an activity event goes out only when it changed.
  void SetMotion(bool stopped, bool arm_moving, bool ptu_moving, bool base_moving);
  void SetController(const std::string& client_id);  // "" when no one holds the arm.

  /// The activity now (the designations running, the controller, motion, observers).
  v1::Activity activity() const;

  class Subscription;
  /// A new observer of `client_id`'s designations (empty: everyone's): its queue starts with the
  /// activity and every designation in progress with its events so far (replay). At most
  /// options.max_observers at once: RESOURCE_EXHAUSTED naming the limit.
  absl::StatusOr<std::unique_ptr<Subscription>> Subscribe(const std::string& client_id);

 private:
  struct Observer {
    std::string client_filter;
    std::deque<v1::WatchEvent> queue;
    bool fell_behind = false;
  };
  struct Running {
    std::string client_id;
    v1::DesignateRequest request;
    int64_t started_ns = 0;
    v1::Stage stage = v1::STAGE_UNSPECIFIED;
    std::vector<v1::DesignateEvent> events;  // the first options_.events_kept.
  };

  void Broadcast(const v1::WatchEvent& event) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void BroadcastActivity() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  v1::Activity ActivityLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void Unsubscribe(const std::shared_ptr<Observer>& observer) ABSL_LOCKS_EXCLUDED(mutex_);

  const WatchHubOptions options_;
  mutable Mutex mutex_;
  std::map<std::string, Running> running_ ABSL_GUARDED_BY(mutex_);  // by designation id.
  std::set<std::shared_ptr<Observer>> observers_ ABSL_GUARDED_BY(mutex_);
  v1::Activity motion_ ABSL_GUARDED_BY(mutex_);  // controlling_client and the motion flags.
};

/// One observer's end: the events queued for it, in order. Unsubscribes when destroyed.
class WatchHub::Subscription {
 public:
  ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  /// The next event, waiting up to `timeout`; none on timeout or once fell_behind().
  std::optional<v1::WatchEvent> Next(std::chrono::milliseconds timeout);
  /// True once the queue overflowed: the observer missed events and must join again.
  bool fell_behind() const;

 private:
  friend class WatchHub;
  Subscription(WatchHub* hub, std::shared_ptr<Observer> observer)
      : hub_(hub), observer_(std::move(observer)) {}
  WatchHub* hub_;
  std::shared_ptr<Observer> observer_;
};

}  // namespace designate::orchestrator_service
