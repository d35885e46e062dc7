#pragma once

// A recorded scene as an organised colour cloud: a 3D sensor's points projected into a camera's
// image, so one file holds what the camera saw and where each pixel's surface is (the layout
// the "recording" driver replays, recording.h beside it). designate-cli record writes it.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "libs/camera/camera_model.h"

namespace designate::hardware {

struct OrganisedCloud {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> p_CP_C;  // row-major, camera optical frame C, NaN: no point.
  cv::Mat bgr;                          // the camera's image, width x height.
  int points_kept = 0;                  // pixels with a point.
};

/// Each point p_CP_C (in C) projected through `camera` (its distortion too); a pixel keeps the
/// nearest point that lands in it (a z-buffer), so surfaces hidden from the camera drop out.
/// INVALID_ARGUMENT when the image is not the camera's size.
absl::StatusOr<OrganisedCloud> OrganiseInCamera(const camera::CameraModel& camera,
                                                const std::vector<Eigen::Vector3f>& p_CP_C,
                                                const cv::Mat& bgr);

/// Writes a binary PCD v0.7 (fields x y z rgb, WIDTH x HEIGHT organised, NaN for no point).
absl::Status WriteColourPcd(const std::string& path, const OrganisedCloud& cloud);

}  // namespace designate::hardware
