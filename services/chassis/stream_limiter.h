#pragma once

// Bounds the long-lived streams a service holds open (docs/limits.md): at most `per_client` for
// one client and `total` for all. A client is its certificate's subject under mutual TLS, else its
// host (the peer address without the port, so new connections do not make a new client).
//
// Acquire returns a slot that frees itself when it goes out of scope (the stream ended). Over a
// limit: RESOURCE_EXHAUSTED naming it. Thread safe.

#include <grpcpp/server_context.h>

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/common/mutex.h"

namespace designate::chassis {

class StreamLimiter {
 public:
  StreamLimiter(size_t per_client, size_t total) : per_client_(per_client), total_(total) {}

  class Slot {
   public:
    Slot(StreamLimiter* limiter, std::string client)
        : limiter_(limiter), client_(std::move(client)) {}
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() { limiter_->Release(client_); }

   private:
    StreamLimiter* limiter_;
    std::string client_;
  };

  /// `what` names the stream in the message ("StreamFrames").
  absl::StatusOr<std::unique_ptr<Slot>> Acquire(const grpc::ServerContext& context,
                                                const std::string& what);
  /// The same for a client already identified (tests).
  absl::StatusOr<std::unique_ptr<Slot>> Acquire(const std::string& client, const std::string& what);

  /// The client a stream counts against: the certificate subject, else the peer's host.
  static std::string ClientKey(const grpc::ServerContext& context);

 private:
  void Release(const std::string& client);
  const size_t per_client_, total_;
  Mutex mutex_;
  std::map<std::string, size_t> open_ ABSL_GUARDED_BY(mutex_);
  size_t total_open_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace designate::chassis
