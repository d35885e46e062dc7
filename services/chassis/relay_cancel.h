#pragma once

// Ends an upstream call as soon as the downstream client goes away. A handler that relays a
// stream (the orchestrator's StreamFrames from the gateway's) blocks in the upstream Read until
// the next message; at a slow rate that would hold its stream slot (docs/limits.md) and a thread
// on both services long after the client left. While a RelayCancel lives, a watcher checks the
// server context every `poll` and cancels the client context once the server's call is cancelled.

#include <grpcpp/client_context.h>
#include <grpcpp/server_context.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace designate::chassis {

class RelayCancel {
 public:
  RelayCancel(grpc::ServerContext* downstream, grpc::ClientContext* upstream,
              std::chrono::milliseconds poll = std::chrono::milliseconds(20));
  RelayCancel(const RelayCancel&) = delete;
  RelayCancel& operator=(const RelayCancel&) = delete;
  /// Stops the watcher; the upstream call is left as it is.
  ~RelayCancel();

  /// True once the watcher cancelled the upstream call because the client went away.
  bool client_gone() const;

 private:
  void Watch(std::chrono::milliseconds poll);

  grpc::ServerContext* const downstream_;
  grpc::ClientContext* const upstream_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  bool client_gone_ = false;
  std::thread watcher_;
};

}  // namespace designate::chassis
