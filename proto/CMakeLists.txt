# designate_proto: the designate.v1 API plus grpc.health.v1 (so reflection can describe the
# built-in health service). Only services and clients link it; the libraries under libs/ never do.
designate_proto_library(designate_proto GRPC
  IMPORT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}"
  PROTOS
    designate/v1/common.proto
    designate/v1/hardware_gateway.proto
    designate/v1/perception.proto
    designate/v1/kinematics.proto
    designate/v1/orchestrator.proto
    grpc/health/v1/health.proto)

# Client-side reflection messages (designate-cli services, service tests).
designate_proto_library(designate_probe_proto
  IMPORT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}"
  PROTOS designate/probe/reflection_probe.proto)

# The wire helpers services and clients share: designate.v1 messages to and from the libraries'
# types (convert: geometry; enums: every enum, both ways; pipeline: the orchestration library's
# types), absl::Status to and from grpc::Status (the one mapping), and TLS credentials.
designate_library(designate_wire
  SOURCES wire/status.cc wire/convert.cc wire/enums.cc wire/pipeline.cc wire/camera_info.cc wire/tls.cc
          wire/description_hash.cc wire/limits.cc
  PUBLIC_DEPS designate_proto designate_geometry designate_camera designate_orchestration gRPC::grpc++
              absl::status absl::statusor
  DEPS absl::strings absl::str_format)
