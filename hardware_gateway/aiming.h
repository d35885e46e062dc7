#pragma once

// Where the pan-tilt unit points its sensor, and the scan windows it may take: the geometry the
// gateway's Aim and Scan answer with, apart from the RPCs.
//
// The aimed link is the mount link of the sensor the PTU carries (when the URDF has it), else the
// tilt joint's child link; the aimed frame in it is the sensor's boresight on +x. Frames: W is
// the rig model's root; angles in radians.

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "hardware_gateway/rig.h"
#include "libs/robot_model/look_at.h"

namespace designate::hardware {

/// The pan and tilt that point the aimed frame at p_W from the joints now. The rig must have a
/// pan-tilt unit.
absl::StatusOr<robot_model::LookAtAngles> LookAtPoint(const Rig& rig, const Eigen::Vector3d& p_W);

/// The sweep that covers `extent_m` around p_W as the sensor sees it, moved inside the tilt
/// limits when it would leave them (a point below the lowest tilt gets the nearest sweep the
/// sensor can make of it). INVALID_ARGUMENT for a negative or non-finite extent.
absl::StatusOr<SweepWindow> LookAtWindow(const Rig& rig, const Eigen::Vector3d& p_W,
                                         double extent_m);

/// The tilts a sensor takes from an explicit window must lie within the PTU's limits: the whole
/// window for a swept sensor, the centre for a pointed one (it points there and takes one frame:
/// the orchestrator sends a window a milliradian wide round a tilt that may sit on a limit), none
/// for a sensor the PTU does not carry (the window does not move it). INVALID_ARGUMENT naming
/// the limits and the joint.
absl::Status CheckTiltsUsed(const SweepWindow& window, geometry::SensorKind kind,
                            const PanTilt& ptu);

}  // namespace designate::hardware
