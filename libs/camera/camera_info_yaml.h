#pragma once

// ROS camera_info YAML (camera_calibration_parsers' format): image_width, image_height,
// camera_name, camera_matrix, distortion_model, distortion_coefficients, rectification_matrix,
// projection_matrix; each matrix as {rows, cols, data}.

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "libs/camera/camera_model.h"

namespace designate::camera {

struct NamedCalibration {
  std::string camera_name;
  camera::CameraCalibration calibration;
};

/// INVALID_ARGUMENT starting with `source` for a missing key, a matrix of the wrong size, or a
/// calibration CameraModel::Create refuses. A missing rectification_matrix is the identity and a
/// missing projection_matrix is [K | 0].
absl::StatusOr<NamedCalibration> ParseCameraInfoYaml(absl::string_view text,
                                                     absl::string_view source);

/// Reads a file; NOT_FOUND when it cannot be read.
absl::StatusOr<NamedCalibration> LoadCameraInfoYaml(const std::string& path);

/// The YAML text for a calibration, readable by ParseCameraInfoYaml and by ROS.
std::string FormatCameraInfoYaml(const NamedCalibration& camera);

}  // namespace designate::camera
