#include "client/channel.h"

#include <grpcpp/create_channel.h>

#include "proto/wire/tls.h"

namespace designate::client {

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelOptions& options) {
  const wire::TlsFiles files{.cert = options.cert, .key = options.key, .ca = options.ca};
  if (!files.enabled())
    return grpc::CreateChannel(options.server, grpc::InsecureChannelCredentials());
  // --ca alone is TLS without a client certificate: designate servers refuse it at the handshake,
  // but a server that only encrypts would take it.
  absl::StatusOr<wire::TlsPem> pem = files.cert.empty() && files.key.empty()
                                         ? wire::LoadTlsCa(files.ca, "--ca")
                                         : wire::LoadTls(files, "--");
  if (!pem.ok()) return pem.status();
  grpc::ChannelArguments arguments;
  if (!options.server_name.empty()) arguments.SetSslTargetNameOverride(options.server_name);
  return grpc::CreateCustomChannel(options.server, wire::ChannelCredentialsFor(&*pem), arguments);
}

}  // namespace designate::client
