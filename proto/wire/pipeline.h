#pragma once

// The orchestration library's types (libs/orchestration) to and from designate.v1, for the
// orchestrator's ports and its Designate adapter. What comes from a peer is checked: an unknown
// enum value or a malformed sensor or base is an error naming the field, never a default.

#include <string>

#include "absl/status/statusor.h"
#include "designate/v1/hardware_gateway.pb.h"
#include "designate/v1/kinematics.pb.h"
#include "designate/v1/orchestrator.pb.h"
#include "designate/v1/perception.pb.h"
#include "libs/orchestration/designation.h"

namespace designate::wire {

orchestration::JointState FromProto(const v1::JointState& joints);
void ToProto(const orchestration::JointState& joints, v1::JointState* out);
orchestration::Trajectory FromProto(const v1::JointTrajectory& trajectory);
void ToProto(const orchestration::Trajectory& trajectory, v1::JointTrajectory* out);
void ToProto(const orchestration::Ray& ray, v1::Ray* out);
/// The ray's frame is the header's.
absl::StatusOr<orchestration::Ray> FromProto(const v1::Ray& ray, absl::string_view field);

void ToProto(const orchestration::RangeSensorInfo& sensor, v1::RangeSensorInfo* out);
/// INVALID_ARGUMENT naming the sensor when its kind, mount or view is malformed.
absl::StatusOr<orchestration::RangeSensorInfo> FromProto(const v1::RangeSensorInfo& sensor);
/// FAILED_PRECONDITION naming the base when MobileBaseInfo::Validate refuses it.
absl::StatusOr<orchestration::MobileBaseInfo> FromProto(const v1::MobileBaseInfo& base);

/// An estimate in `frame_id` (the ray's).
absl::StatusOr<orchestration::PoiEstimate> FromProto(const v1::EstimatePoiResponse& estimate,
                                                     const std::string& frame_id);
void ToProto(const orchestration::PoiEstimate& estimate, v1::EstimatePoiResponse* out);
orchestration::ScanPlan FromProto(const v1::PlanScanResponse& window);
orchestration::CastOutcome FromProto(const v1::CastRayResponse& cast);
orchestration::VoxelSet FromProto(const v1::VoxelSet& voxels);
void ToProto(const orchestration::VoxelSet& voxels, v1::VoxelSet* out);

/// A point of the result, stamped with its frame.
void ToProto(const Eigen::Vector3d& p_FoP_F, const std::string& frame_id, v1::PointStamped* out);
void ToProto(const orchestration::ApproachPlan& plan, v1::Approach* out);
/// Fills `out` afresh but for its designation_id; every point in `base_frame` (B).
void ToProto(const orchestration::DesignationResult& result, const std::string& base_frame,
             v1::DesignateResult* out);

}  // namespace designate::wire
