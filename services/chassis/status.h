#pragma once

// The one place where absl::Status (what our libraries return) becomes grpc::Status (what a
// service answers), and back for calls to peer services. The canonical codes are the same
// numbers in both, so the mapping is exact; messages are kept.

#include <grpcpp/support/status.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace designate::chassis {

grpc::Status ToGrpcStatus(const absl::Status& status);

/// A peer's answer as an absl::Status whose message names the peer ("perception: ...").
absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view peer);

}  // namespace designate::chassis
