#include "services/chassis/relay_cancel.h"

namespace designate::chassis {

RelayCancel::RelayCancel(grpc::ServerContext* downstream, grpc::ClientContext* upstream,
                         std::chrono::milliseconds poll)
    : RelayCancel([downstream] { return downstream->IsCancelled(); }, upstream, poll) {}

RelayCancel::RelayCancel(std::function<bool()> cancelled, grpc::ClientContext* upstream,
                         std::chrono::milliseconds poll)
    : cancelled_(std::move(cancelled)),
      upstream_(upstream),
      watcher_([this, poll] { Watch(poll); }) {}

RelayCancel::~RelayCancel() {
  {
    MutexLock lock(&mutex_);
    done_ = true;
  }
  watcher_.join();
}

bool RelayCancel::client_gone() const {
  MutexLock lock(&mutex_);
  return client_gone_;
}

void RelayCancel::Watch(std::chrono::milliseconds poll) {
  MutexLock lock(&mutex_);
  while (!done_) {
    if (cancelled_()) {
      client_gone_ = true;
      upstream_->TryCancel();
      return;
    }
    const auto done = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return done_; };
    mutex_.AwaitWithTimeout(done, poll);
  }
}

}  // namespace designate::chassis
