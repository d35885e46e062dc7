#include "proto/wire/status.h"

#include "absl/strings/str_cat.h"

namespace designate::wire {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view peer) {
  if (status.ok()) return absl::OkStatus();
  return StatusFromCode(
      status.error_code(),
      peer.empty() ? status.error_message() : absl::StrCat(peer, ": ", status.error_message()));
}

absl::Status StatusFromCode(int code, absl::string_view message) {
  constexpr int kLastCanonicalCode = static_cast<int>(absl::StatusCode::kUnauthenticated);
  if (code == 0) return absl::OkStatus();
  if (code < 0 || code > kLastCanonicalCode) {
    return absl::UnknownError(absl::StrCat("status code ", code, ": ", message));
  }
  return absl::Status(static_cast<absl::StatusCode>(code), message);
}

}  // namespace designate::wire
