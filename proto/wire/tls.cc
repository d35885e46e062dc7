#include "proto/wire/tls.h"

#include <grpc/grpc_security_constants.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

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
  return grpc::SslServerCredentials(options);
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
