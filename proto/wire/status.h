#pragma once

// The one place where absl::Status (what our libraries return) becomes grpc::Status (what a
// service answers), and back for calls to peer services. The canonical codes are the same
// numbers in both, so the mapping is exact; messages are kept.

#include <grpcpp/support/status.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace designate::wire {

grpc::Status ToGrpcStatus(const absl::Status& status);

/// A peer's answer as an absl::Status whose message names the peer ("perception: ..."); with an
/// empty `peer` the message is kept as it is.
absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view peer = "");

/// A canonical code received as a number (a reflection error's, say) as an absl::Status: UNKNOWN
/// for a number outside the canonical codes.
absl::Status StatusFromCode(int code, absl::string_view message);

}  // namespace designate::wire
