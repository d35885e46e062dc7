#include "proto/wire/tls.h"

#include <grpc/grpc_security_constants.h>
#include <grpcpp/security/auth_metadata_processor.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace designate::wire {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, absl::string_view what,
                                    const std::string& base_dir) {
  std::filesystem::path p(path);
  if (!base_dir.empty() && p.is_relative()) p = std::filesystem::path(base_dir) / p;
  std::ifstream in(p, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(what, " '", p.string(), "' cannot be read"));
  std::stringstream bytes;
  bytes << in.rdbuf();
  if (!absl::StrContains(bytes.str(), "-----BEGIN ")) {
    return absl::InvalidArgumentError(absl::StrCat(what, " '", p.string(), "' holds no PEM block"));
  }
  return bytes.str();
}

// Who may call: every call's client identity (its certificate's common name and DNS subject
// alternative names) against a list, after the handshake verified the certificate. Health and
// reflection are open to any verified client.
class AllowedClients final : public grpc::AuthMetadataProcessor {
 public:
  explicit AllowedClients(std::vector<std::string> allowed) : allowed_(std::move(allowed)) {}

  bool IsBlocking() const override { return false; }  // no I/O: answered on the call's thread.

  grpc::Status Process(const InputMetadata& metadata, grpc::AuthContext* context, OutputMetadata*,
                       OutputMetadata*) override {
    const auto path = metadata.find(":path");
    std::string method =
        path == metadata.end() ? "" : std::string(path->second.data(), path->second.size());
    if (absl::StartsWith(method, "/")) method.erase(0, 1);
    if (absl::StartsWith(method, "grpc.health.v1.Health/") ||
        absl::StartsWith(method, "grpc.reflection.")) {
      return grpc::Status::OK;
    }
    std::vector<std::string> names;
    for (const char* property : {GRPC_X509_CN_PROPERTY_NAME, GRPC_X509_SAN_PROPERTY_NAME}) {
      for (const grpc::string_ref& value : context->FindPropertyValues(property)) {
        names.emplace_back(value.data(), value.size());
      }
    }
    for (const std::string& name : names) {
      if (std::find(allowed_.begin(), allowed_.end(), name) != allowed_.end()) {
        return grpc::Status::OK;
      }
    }
    return grpc::Status(
        grpc::StatusCode::PERMISSION_DENIED,
        absl::StrCat("client '", names.empty() ? "(no name)" : names.front(), "' may not call ",
                     method.empty() ? "this port's services" : method, ": this port allows only ",
                     absl::StrJoin(allowed_, ", ")));
  }

 private:
  const std::vector<std::string> allowed_;
};

}  // namespace

absl::StatusOr<TlsPem> LoadTls(const TlsFiles& files, absl::string_view prefix,
                               const std::string& base_dir, const char* ca_key) {
  struct Part {
    const std::string& path;
    const char* name;
    std::string* out;
  };
  TlsPem pem;
  for (const Part& part : {Part{files.cert, "cert", &pem.cert}, Part{files.key, "key", &pem.key},
                           Part{files.ca, ca_key, &pem.ca}}) {
    const std::string what = absl::StrCat(prefix, part.name);
    if (part.path.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is missing: mutual TLS needs cert, key and ", ca_key, " together"));
    }
    absl::StatusOr<std::string> text = ReadPem(part.path, what, base_dir);
    if (!text.ok()) return text.status();
    *part.out = *std::move(text);
  }
  return pem;
}

absl::StatusOr<TlsPem> LoadTlsCa(const std::string& ca, absl::string_view flag) {
  absl::StatusOr<std::string> text = ReadPem(ca, flag, "");
  if (!text.ok()) return text.status();
  return TlsPem{.cert = "", .key = "", .ca = *std::move(text)};
}

std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const TlsPem* pem) {
  if (pem == nullptr) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions options(
      GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  options.pem_root_certs = pem->ca;
  options.pem_key_cert_pairs.push_back({pem->key, pem->cert});
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::SslServerCredentials(options);
  if (!pem->allowed_clients.empty()) {
    credentials->SetAuthMetadataProcessor(std::make_shared<AllowedClients>(pem->allowed_clients));
  }
  return credentials;
}

std::shared_ptr<grpc::ChannelCredentials> ChannelCredentialsFor(const TlsPem* pem) {
  if (pem == nullptr) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = pem->ca;
  if (!pem->cert.empty()) {
    options.pem_private_key = pem->key;
    options.pem_cert_chain = pem->cert;
  }
  return grpc::SslCredentials(options);
}

std::string PeerCertificateSubject(const grpc::ServerContext& context) {
  const std::shared_ptr<const grpc::AuthContext> auth = context.auth_context();
  if (auth == nullptr || !auth->IsPeerAuthenticated()) return "";
  for (const grpc::string_ref& value : auth->FindPropertyValues(GRPC_X509_SUBJECT_PROPERTY_NAME)) {
    return std::string(value.data(), value.size());
  }
  for (const grpc::string_ref& value : auth->FindPropertyValues(GRPC_X509_CN_PROPERTY_NAME)) {
    return absl::StrCat("CN=", absl::string_view(value.data(), value.size()));
  }
  return "";
}

}  // namespace designate::wire

// Sanitizer builds only. LeakSanitizer reads this at exit. Now and then, under load, a TLS
// handshake runs on one of gRPC's executor threads, not on the caller's. OpenSSL then gives that
// thread its own random generators and error queue, and nothing frees them before the process
// ends: LeakSanitizer reports about 10 kB. It happened in 1 to 3 of 100 designate-cli calls over
// mutual TLS on a loaded machine, and it failed the TLS test in CI. Our code never calls OpenSSL
// itself; it reaches OpenSSL only through gRPC. So an allocation made inside libcrypto is
// gRPC's and OpenSSL's to free. Our own leaks, a leaked channel included, are made in our code
// or in libgrpc, and are still reported. Only a binary that links this file (every one that
// speaks TLS) gets this suppression.
#if defined(__SANITIZE_ADDRESS__)
#define DESIGNATE_LEAK_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DESIGNATE_LEAK_SANITIZER 1
#endif
#endif
#ifdef DESIGNATE_LEAK_SANITIZER
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libcrypto.so\n";
}
#endif
