#pragma once

// Conversions between the gateway's protos and the hardware library's types.

#include "designate/v1/hardware_gateway.pb.h"
#include "hardware_gateway/devices.h"

namespace designate::gateway_service {

void ToJointState(const hardware::JointSnapshot& snapshot, v1::JointState* out);

/// INVALID_ARGUMENT naming the point and field: positions not one per joint name, a negative or
/// non-increasing time. Values are checked against the arm by Manipulator::Validate.
absl::StatusOr<hardware::ArmTrajectory> FromProto(const v1::JointTrajectory& trajectory);

/// The layout of the clouds the gateway streams: float32 x, y, z, 12 bytes a point.
void FillXyzLayout(v1::PointCloud* layout);

/// Appends points as little-endian float32 x, y, z.
void AppendXyz(const std::vector<Eigen::Vector3f>& points, std::string* data);

}  // namespace designate::gateway_service
