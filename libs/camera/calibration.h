#pragma once

// Camera calibration from checkerboard images with OpenCV (Zhang's method, as the paper uses):
// finds the inner corners in each image, refines them to sub-pixel, and fits K and plumb_bob D.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/camera/camera_info_yaml.h"

namespace designate::camera {

struct CheckerboardPattern {
  int inner_cols = 9;      // inner corners along a row.
  int inner_rows = 6;      // inner corners along a column.
  double square_m = 0.04;  // edge of one square.
};

struct CalibrationResult {
  NamedCalibration camera;
  double rms_reprojection_px = 0.0;
  int images_used = 0;
  std::vector<std::string> skipped;  // images where the pattern was not found, with the reason.
};

/// Calibrates from encoded images (PNG or JPEG bytes), named for messages. INVALID_ARGUMENT for a
/// bad pattern, images of different sizes or an undecodable image; FAILED_PRECONDITION when the
/// pattern is found in fewer than 3 images.
absl::StatusOr<CalibrationResult> CalibrateCamera(
    const std::vector<std::pair<std::string, std::string>>& images,
    const CheckerboardPattern& pattern, const std::string& camera_name);

}  // namespace designate::camera
