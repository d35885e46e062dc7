#pragma once

// How designate's clients reach a server: plaintext, or mutual TLS with --ca (the CA that signed
// the server's certificate), --cert and --key (the client's own certificate and key). With TLS on,
// the orchestrator records the certificate's subject as the client's identity.

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace designate::client {

struct ChannelOptions {
  std::string server = "127.0.0.1:50050";  // HOST:PORT.
  std::string ca, cert, key;               // PEM paths; all empty: plaintext.
  // With TLS: the name the server's certificate must carry (empty: the host of `server`).
  std::string server_name;
};

/// A channel to options.server: plaintext without TLS files, TLS with `ca` alone, mutual TLS with
/// all three. INVALID_ARGUMENT or NOT_FOUND naming the flag when cert or key comes without the
/// others, or a file cannot be read.
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelOptions& options);

}  // namespace designate::client
