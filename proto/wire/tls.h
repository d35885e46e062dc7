#pragma once

// Transport security for designate's links: mutual TLS (both sides show a certificate signed by
// a CA the other trusts). Files are read once, at start-up, so a bad path is a configuration error
// (exit 2) rather than a failure on the first call.
//
// Server side (`server.tls` in any server's config): its certificate and key, and the CA that
// client certificates must chain to; a client without a certificate, or with one from another CA,
// is refused at the handshake. Client side (designate-cli, designate-ocu, `peers.tls` for the
// orchestrator's and perception's internal links): the CA that signs the server's certificate,
// and the client's own certificate and key.

#include <grpcpp/security/credentials.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_context.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace designate::wire {

/// Paths to PEM files; all empty means plaintext.
struct TlsFiles {
  std::string cert;  // this side's certificate (chain).
  std::string key;   // its private key.
  std::string ca;    // the CA that signs the other side's certificates.

  bool enabled() const { return !cert.empty() || !key.empty() || !ca.empty(); }
};

/// The files' contents.
struct TlsPem {
  std::string cert, key, ca;
  // Server side only: the client identities (a certificate's common name or one of its DNS
  // subject alternative names) that may call this port's services. Empty: any certificate `ca`
  // signed. Health and reflection stay open to every verified client (probes, grpcurl).
  std::vector<std::string> allowed_clients;
};

/// Reads `files` (relative paths against `base_dir` when it is not empty). All three are needed:
/// INVALID_ARGUMENT naming the missing one as `prefix` + its key ("server.tls.cert", "--cert"; the
/// CA's key is `ca_key`); NOT_FOUND naming an unreadable file; INVALID_ARGUMENT for a file that
/// holds no PEM block.
absl::StatusOr<TlsPem> LoadTls(const TlsFiles& files, absl::string_view prefix,
                               const std::string& base_dir = "", const char* ca_key = "ca");

/// Only a CA (`flag` names it in errors): TLS that verifies the server but shows no certificate.
absl::StatusOr<TlsPem> LoadTlsCa(const std::string& ca, absl::string_view flag);

/// Server credentials that require and verify a client certificate, and with
/// pem->allowed_clients refuse every other client's calls PERMISSION_DENIED (naming the client,
/// the method and who may call it); insecure ones without `pem`.
std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const TlsPem* pem);
/// Channel credentials that verify the server against pem->ca and present pem->cert (when it has
/// one); insecure ones without `pem`.
std::shared_ptr<grpc::ChannelCredentials> ChannelCredentialsFor(const TlsPem* pem);

/// The subject of the client's verified certificate ("CN=ocu-1,O=..."), or "" on a plaintext
/// call.
std::string PeerCertificateSubject(const grpc::ServerContext& context);

}  // namespace designate::wire
