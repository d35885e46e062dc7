#pragma once

// URDF to RobotModel, with urdfdom. Missing mesh files are not an error: meshes are not opened.
//
// Errors are INVALID_ARGUMENT with the reason and the element: text that is not XML, no root
// link, a cycle, a revolute or prismatic joint without limits, an unknown parent or child link, a
// value that is not a finite number (NaN in an origin), a floating or planar joint (unsupported).
// Text over the size, depth, link or joint limits of urdf_limits.h: RESOURCE_EXHAUSTED, before any
// XML parser runs.
// urdfdom reports its own errors through console_bridge; they are captured into the status
// message, not printed.
//
// Thread safety: safe to call from several threads (parses are serialised, since console_bridge's
// output handler is process-wide).

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

absl::StatusOr<RobotModel> ParseUrdf(absl::string_view urdf_xml);

/// Reads and parses a URDF file. A file that cannot be read: NOT_FOUND naming the path.
absl::StatusOr<RobotModel> LoadUrdfFile(const std::string& path);

}  // namespace designate::robot_model
