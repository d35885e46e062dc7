#pragma once

// A calibrated camera with ROS sensor_msgs/CameraInfo semantics: K and D describe the raw
// (distorted) image, R rotates the optical frame into the rectified frame, P projects into the
// rectified image. Distortion models: "plumb_bob" (k1 k2 t1 t2 k3), "rational_polynomial"
// (k1 k2 t1 t2 k3 k4 k5 k6) and "equidistant" (k1 k2 k3 k4, the fisheye model).
//
// Frames and units: the optical frame C has +z forward, +x right, +y down; pixels have their
// origin at the top-left pixel's centre, +u right, +v down. Rays are unit vectors in C.
//
// Pixel to ray undistorts with OpenCV's undistortPoints (cv::fisheye for equidistant), then
// refines with Gauss-Newton against the forward model so that Project(PixelToRay(px)) returns px
// to well under 1e-6 px even with strong distortion.
//
// Thread safety: immutable after Create(); const methods may run concurrently.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace designate::camera {

struct CameraCalibration {
  int width = 0;   // pixels.
  int height = 0;  // pixels.
  std::string distortion_model = "plumb_bob";
  std::vector<double> D;
  std::array<double, 9> K{};  // row-major, pixels.
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 12> P{};  // row-major, pixels; all zero: [K | 0].
};

enum class ImageKind { kRaw, kRectified };

class CameraModel {
 public:
  /// INVALID_ARGUMENT naming the problem: a size that is not positive, an unknown distortion
  /// model, the wrong number of coefficients, a value that is not finite, a focal length that is
  /// not positive, R not a rotation.
  static absl::StatusOr<CameraModel> Create(const CameraCalibration& calibration);

  int width() const { return calibration_.width; }
  int height() const { return calibration_.height; }
  const CameraCalibration& calibration() const { return calibration_; }

  /// The unit ray in the optical frame through pixel px of the raw or rectified image.
  /// INVALID_ARGUMENT for a pixel that is not finite or lies outside the image.
  absl::StatusOr<Eigen::Vector3d> PixelToRay(const Eigen::Vector2d& px,
                                             ImageKind kind = ImageKind::kRaw) const;

  /// The pixel where a point (or direction) p_C in the optical frame appears. INVALID_ARGUMENT
  /// when it is not finite or not in front of the camera (z <= 0).
  absl::StatusOr<Eigen::Vector2d> Project(const Eigen::Vector3d& p_C,
                                          ImageKind kind = ImageKind::kRaw) const;

 private:
  explicit CameraModel(CameraCalibration calibration) : calibration_(std::move(calibration)) {}
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;  // raw pixel of (x/z, y/z).

  CameraCalibration calibration_;
};

}  // namespace designate::camera
