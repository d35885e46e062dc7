#include "services/chassis/relay_cancel.h"

namespace designate::chassis {

RelayCancel::RelayCancel(grpc::ServerContext* downstream, grpc::ClientContext* upstream,
                         std::chrono::milliseconds poll)
    : downstream_(downstream), upstream_(upstream), watcher_([this, poll] { Watch(poll); }) {}

RelayCancel::~RelayCancel() {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  watcher_.join();
}

bool RelayCancel::client_gone() const {
  std::lock_guard lock(mutex_);
  return client_gone_;
}

void RelayCancel::Watch(std::chrono::milliseconds poll) {
  std::unique_lock lock(mutex_);
  while (!done_) {
    if (downstream_->IsCancelled()) {
      client_gone_ = true;
      upstream_->TryCancel();
      return;
    }
    wake_.wait_for(lock, poll, [this] { return done_; });
  }
}

}  // namespace designate::chassis
