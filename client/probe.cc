#include "client/probe.h"

#include <grpcpp/client_context.h>
#include <grpcpp/impl/rpc_method.h>
#include <grpcpp/support/sync_stream.h>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "designate/probe/reflection_probe.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "proto/wire/status.h"

namespace designate::client {
namespace {

using probe::ReflectionRequest;
using probe::ReflectionResponse;

constexpr char kReflectionMethod[] =
    "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";

/// One request/response exchange on the reflection stream. Generated stubs cannot be used here
/// (see reflection_probe.proto), so this drives the stream the way generated code does.
absl::StatusOr<ReflectionResponse> AskReflection(const std::shared_ptr<grpc::Channel>& channel,
                                                 const ReflectionRequest& request,
                                                 std::chrono::milliseconds timeout) {
  const grpc::internal::RpcMethod method(kReflectionMethod,
                                         grpc::internal::RpcMethod::BIDI_STREAMING, channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  std::unique_ptr<grpc::ClientReaderWriter<ReflectionRequest, ReflectionResponse>> stream(
      grpc::internal::ClientReaderWriterFactory<ReflectionRequest, ReflectionResponse>::Create(
          channel.get(), method, &context));
  ReflectionResponse response;
  const bool exchanged = stream->Write(request) && stream->Read(&response);
  stream->WritesDone();
  if (!exchanged) {
    context.TryCancel();
    grpc::Status status = stream->Finish();
    if (status.ok()) return absl::UnknownError("the reflection stream ended without an answer");
    return wire::FromGrpcStatus(status);
  }
  ReflectionResponse extra;
  while (stream->Read(&extra)) {
  }
  if (grpc::Status status = stream->Finish(); !status.ok()) return wire::FromGrpcStatus(status);
  if (response.has_error_response()) {
    return wire::StatusFromCode(response.error_response().error_code(),
                                response.error_response().error_message());
  }
  return response;
}

}  // namespace

absl::StatusOr<std::vector<std::string>> ListServicesByReflection(
    const std::shared_ptr<grpc::Channel>& channel, std::chrono::milliseconds timeout) {
  ReflectionRequest request;
  request.set_list_services("*");
  absl::StatusOr<ReflectionResponse> response = AskReflection(channel, request, timeout);
  if (!response.ok()) return response.status();
  std::vector<std::string> names;
  for (const auto& service : response->list_services_response().service()) {
    names.push_back(service.name());
  }
  std::sort(names.begin(), names.end());
  return names;
}

absl::StatusOr<std::vector<std::string>> DescribeSymbolByReflection(
    const std::shared_ptr<grpc::Channel>& channel, absl::string_view symbol,
    std::chrono::milliseconds timeout) {
  ReflectionRequest request;
  request.set_file_containing_symbol(std::string(symbol));
  absl::StatusOr<ReflectionResponse> response = AskReflection(channel, request, timeout);
  if (!response.ok()) return response.status();
  const auto& files = response->file_descriptor_response().file_descriptor_proto();
  return std::vector<std::string>(files.begin(), files.end());
}

absl::StatusOr<std::string> CheckHealth(const std::shared_ptr<grpc::Channel>& channel,
                                        absl::string_view service,
                                        std::chrono::milliseconds timeout) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(std::string(service));
  grpc::health::v1::HealthCheckResponse response;
  if (grpc::Status status = stub->Check(&context, request, &response); !status.ok()) {
    return wire::FromGrpcStatus(status);
  }
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

}  // namespace designate::client
