#include "services/chassis/stream_limiter.h"

#include "absl/strings/str_cat.h"
#include "proto/wire/tls.h"

namespace designate::chassis {

std::string StreamLimiter::ClientKey(const grpc::ServerContext& context) {
  if (std::string subject = wire::PeerCertificateSubject(context); !subject.empty()) {
    return subject;
  }
  const std::string peer = context.peer();  // "ipv4:127.0.0.1:54321", "ipv6:[::1]:54321".
  const size_t colon = peer.rfind(':');
  return colon == std::string::npos || colon < peer.find(':') + 1 ? peer : peer.substr(0, colon);
}

absl::StatusOr<std::unique_ptr<StreamLimiter::Slot>> StreamLimiter::Acquire(
    const grpc::ServerContext& context, const std::string& what) {
  return Acquire(ClientKey(context), what);
}

absl::StatusOr<std::unique_ptr<StreamLimiter::Slot>> StreamLimiter::Acquire(
    const std::string& client, const std::string& what) {
  MutexLock lock(&mutex_);
  if (open_[client] >= per_client_) {
    return absl::ResourceExhaustedError(absl::StrCat(what, ": client '", client, "' holds ",
                                                     open_[client], " streams, the limit of ",
                                                     per_client_, " per client"));
  }
  if (total_open_ >= total_) {
    return absl::ResourceExhaustedError(
        absl::StrCat(what, ": ", total_open_, " streams are open, the limit of ", total_));
  }
  ++open_[client];
  ++total_open_;
  return std::make_unique<Slot>(this, client);
}

void StreamLimiter::Release(const std::string& client) {
  MutexLock lock(&mutex_);
  if (--open_[client] == 0) open_.erase(client);
  --total_open_;
}

}  // namespace designate::chassis
