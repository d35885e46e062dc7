#pragma once

// Renders what a calibrated camera sees of a ShapeSet by casting one ray per pixel (or per
// sub-pixel, then averaged), so the image is exactly the camera model's: the ray of raw pixel px
// is the CameraCalibration's undistorted ray, and distortion appears as the real lens would
// show it. Lambertian shading with ambient light and a small headlight term so faces that turn
// away from the sun stay distinct. OpenCV stays inside the .cc.
//
// Thread safety: Render() is const and may run concurrently; it uses OpenCV's thread pool.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/camera/camera_model.h"

namespace designate::hardware {

struct Lighting {
  Eigen::Vector3d direction_W =
      Eigen::Vector3d(0.3, 0.2, -1.0).normalized();  // unit, sun to scene.
  double ambient = 0.4;
};

class SceneRenderer {
 public:
  /// `supersample` rays per pixel side (1..4). INVALID_ARGUMENT when the calibration is invalid
  /// or its model is not plumb_bob or rational_polynomial.
  static absl::StatusOr<SceneRenderer> Create(const camera::CameraCalibration& calibration,
                                              int supersample = 1);
  /// What Create() checks, without building the per-pixel rays (which takes a while).
  static absl::Status Check(const camera::CameraCalibration& calibration, int supersample);

  int width() const { return width_; }
  int height() const { return height_; }

  /// Row-major 8-bit BGR pixels (width * height * 3) seen from the optical frame C at X_WC.
  std::vector<uint8_t> Render(const ShapeSet& world, const Eigen::Isometry3d& X_WC,
                              const Lighting& lighting) const;

  /// JPEG bytes of a BGR image of this renderer's size.
  std::string EncodeJpeg(const std::vector<uint8_t>& bgr, int quality) const;

 private:
  SceneRenderer() = default;
  int width_ = 0, height_ = 0, supersample_ = 1;
  std::vector<Eigen::Vector3f> rays_C_;  // unit rays, sub-pixel row-major.
  // Each kTile x kTile block of pixels (row-major over the blocks): a cone around axis_C that
  // holds all its rays, so a frame casts the block only against the shapes the cone meets.
  static constexpr int kTile = 16;
  struct TileCone {
    Eigen::Vector3d axis_C;
    double half_angle_rad;
  };
  TileCone ConeOfTile(int tx, int ty) const;
  std::vector<TileCone> tiles_;
  int tile_columns_ = 0;
};

}  // namespace designate::hardware
