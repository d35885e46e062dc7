#pragma once

// Client-side checks any designate server answers: gRPC health (grpc.health.v1) and server
// reflection (grpc.reflection.v1alpha). Used by designate-cli and the service tests.

#include <grpcpp/channel.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace designate::client {

/// The services a server lists through reflection, sorted. UNAVAILABLE (naming the peer's answer)
/// when the server cannot be reached in time.
absl::StatusOr<std::vector<std::string>> ListServicesByReflection(
    const std::shared_ptr<grpc::Channel>& channel, std::chrono::milliseconds timeout);

/// The serialized FileDescriptorProtos reflection returns for a symbol (a service or message).
/// NOT_FOUND when reflection does not know the symbol.
absl::StatusOr<std::vector<std::string>> DescribeSymbolByReflection(
    const std::shared_ptr<grpc::Channel>& channel, absl::string_view symbol,
    std::chrono::milliseconds timeout);

/// "SERVING", "NOT_SERVING", "UNKNOWN" or "SERVICE_UNKNOWN" for `service` ("" = the whole server).
/// NOT_FOUND when the server does not know the service.
absl::StatusOr<std::string> CheckHealth(const std::shared_ptr<grpc::Channel>& channel,
                                        absl::string_view service,
                                        std::chrono::milliseconds timeout);

}  // namespace designate::client
