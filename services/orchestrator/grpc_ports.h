#pragma once

// The orchestration library's three ports (libs/orchestration/ports.h) over gRPC stubs of the
// hardware gateway, perception and kinematics: each call converts to the wire, sets a deadline,
// and turns the answer (or a failed call, through wire::FromGrpcStatus, naming the peer) back.
// One set of ports serves one designation, from one thread.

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

/// Each port borrows its stub, which must outlive it.
/// Sets `context`'s deadline `seconds` from now: every call the orchestrator makes to a peer.
void SetDeadline(grpc::ClientContext* context, double seconds);

std::unique_ptr<orchestration::Devices> MakeGrpcDevices(v1::HardwareGateway::Stub* gateway,
                                                        CallTimeouts timeouts);
std::unique_ptr<orchestration::Perception> MakeGrpcPerception(v1::Perception::Stub* perception,
                                                              CallTimeouts timeouts);
std::unique_ptr<orchestration::Kinematics> MakeGrpcKinematics(v1::Kinematics::Stub* kinematics,
                                                              CallTimeouts timeouts);

/// The frame perception's map is in (GetMapInfo).
absl::StatusOr<std::string> MapFrameOf(v1::Perception::Stub* perception, CallTimeouts timeouts);

// Conversions the adapter shares with the ports.
orchestration::JointState FromProto(const v1::JointState& joints);
void ToProto(const orchestration::JointState& joints, v1::JointState* out);
orchestration::Trajectory FromProto(const v1::JointTrajectory& trajectory);
void ToProto(const orchestration::Trajectory& trajectory, v1::JointTrajectory* out);
void ToProto(const orchestration::Ray& ray, v1::Ray* out);
void ToProto(const orchestration::RangeSensorInfo& sensor, v1::RangeSensorInfo* out);
/// FAILED_PRECONDITION when the gateway describes a base the pipeline cannot drive.
absl::StatusOr<orchestration::MobileBaseInfo> BaseFromProto(const v1::MobileBaseInfo& base);
/// INVALID_ARGUMENT naming the sensor when its mount or view is malformed.
absl::StatusOr<orchestration::RangeSensorInfo> FromProto(const v1::RangeSensorInfo& sensor);

}  // namespace designate::orchestrator_service
