#pragma once

// Ends an upstream call as soon as the reason for it goes away, while the caller is blocked in
// it. A handler that relays a stream (the orchestrator's StreamFrames from the gateway's) blocks
// in the upstream Read until the next message; at a slow rate that would hold its stream slot
// (docs/limits.md) and a thread on both services long after the client left. A designation's
// call to a peer (a scan, a move, planning) must end on a Stop even while the peer is silent.
// While a RelayCancel lives, a watcher thread asks every `poll` whether to cancel (the
// downstream client's call was cancelled, or the given predicate says so) and then cancels the
// upstream client context.

#include <grpcpp/client_context.h>
#include <grpcpp/server_context.h>

#include <chrono>
#include <functional>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "libs/common/mutex.h"

namespace designate::chassis {

class RelayCancel {
 public:
  /// Cancels `upstream` once `downstream` (the server call being served) is cancelled.
  RelayCancel(grpc::ServerContext* downstream, grpc::ClientContext* upstream,
              std::chrono::milliseconds poll = std::chrono::milliseconds(20));
  /// Cancels `upstream` once `cancelled` answers true; it is called from the watcher thread, so
  /// it must be thread-safe.
  RelayCancel(std::function<bool()> cancelled, grpc::ClientContext* upstream,
              std::chrono::milliseconds poll);
  RelayCancel(const RelayCancel&) = delete;
  RelayCancel& operator=(const RelayCancel&) = delete;
  /// Stops the watcher; the upstream call is left as it is. Destroy it before `upstream`.
  ~RelayCancel();

  /// True once the watcher cancelled the upstream call.
  bool client_gone() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void Watch(std::chrono::milliseconds poll) ABSL_LOCKS_EXCLUDED(mutex_);

  const std::function<bool()> cancelled_;
  grpc::ClientContext* const upstream_;
  mutable Mutex mutex_;
  bool done_ ABSL_GUARDED_BY(mutex_) = false;
  bool client_gone_ ABSL_GUARDED_BY(mutex_) = false;
  std::thread watcher_;  // last: it starts once the members above exist.
};

}  // namespace designate::chassis
