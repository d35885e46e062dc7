#pragma once

// The orchestration library's three ports (libs/orchestration/ports.h) over gRPC stubs of the
// hardware gateway (grpc_devices.cc), perception (grpc_perception.cc) and kinematics
// (grpc_kinematics.cc): each call converts to the wire (proto/wire/pipeline.h), sets a deadline,
// and turns the answer (or a failed call, through wire::FromGrpcStatus, naming the peer) back.
// A call that can take long (a scan, a move, a drive, planning) is cancelled on the wire within
// kCancelPoll once the designation is cancelled, even while it waits for the peer.
// One set of ports serves one designation, from one thread.

#include <chrono>
#include <memory>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "libs/orchestration/ports.h"

namespace designate::orchestrator_service {

/// Deadlines of the calls the ports make, in seconds.
struct CallTimeouts {
  double call_s = 10.0;        // every unary call.
  double scan_s = 120.0;       // Aim, and Scan with its insertion.
  double plan_slack_s = 10.0;  // PlanPath's deadline is its planning time plus this.
};

/// Sets `context`'s deadline `seconds` from now: every call the orchestrator makes to a peer.
void SetDeadline(grpc::ClientContext* context, double seconds);

/// How often a long call to a peer asks whether its designation was cancelled
/// (chassis::RelayCancel watches it).
inline constexpr std::chrono::milliseconds kCancelPoll{10};

/// Each port borrows its stub, which must outlive it.
std::unique_ptr<orchestration::Devices> MakeGrpcDevices(v1::HardwareGateway::Stub* gateway,
                                                        CallTimeouts timeouts);
std::unique_ptr<orchestration::Perception> MakeGrpcPerception(v1::Perception::Stub* perception,
                                                              CallTimeouts timeouts);
std::unique_ptr<orchestration::Kinematics> MakeGrpcKinematics(v1::Kinematics::Stub* kinematics,
                                                              CallTimeouts timeouts);

/// The frame perception's map is in (GetMapInfo).
absl::StatusOr<std::string> MapFrameOf(v1::Perception::Stub* perception, CallTimeouts timeouts);

}  // namespace designate::orchestrator_service
