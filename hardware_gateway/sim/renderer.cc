#include "hardware_gateway/sim/renderer.h"

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"

namespace designate::hardware {
namespace {

constexpr float kSky[3] = {225, 205, 185};  // B, G, R: a pale blue sky.
constexpr double kMaxDistance = 200.0;      // m.

Rgb Shade(const RayHit& hit, const Eigen::Vector3d& d_W, const Lighting& lighting) {
  const double sun = std::max(0.0, -hit.normal_W.dot(lighting.direction_W));
  const double head = std::abs(hit.normal_W.dot(d_W));
  const double f =
      std::min(1.0, lighting.ambient + (1 - lighting.ambient) * (0.75 * sun + 0.25 * head));
  return {static_cast<float>(hit.color.r * f), static_cast<float>(hit.color.g * f),
          static_cast<float>(hit.color.b * f)};
}

}  // namespace

absl::Status SceneRenderer::Check(const camera::CameraCalibration& calibration, int supersample) {
  if (absl::StatusOr<camera::CameraModel> model = camera::CameraModel::Create(calibration);
      !model.ok()) {
    return model.status();
  }
  if (calibration.distortion_model != "plumb_bob" &&
      calibration.distortion_model != "rational_polynomial") {
    return absl::InvalidArgumentError(
        absl::StrCat("the simulated camera renders plumb_bob or rational_polynomial, not '",
                     calibration.distortion_model, "'"));
  }
  if (supersample < 1 || supersample > 4) {
    return absl::InvalidArgumentError(absl::StrCat("supersample must be 1..4, got ", supersample));
  }
  return absl::OkStatus();
}

absl::StatusOr<SceneRenderer> SceneRenderer::Create(const camera::CameraCalibration& calibration,
                                                    int supersample) {
  if (absl::Status s = Check(calibration, supersample); !s.ok()) return s;
  SceneRenderer renderer;
  renderer.width_ = calibration.width;
  renderer.height_ = calibration.height;
  renderer.supersample_ = supersample;
  const int w = calibration.width * supersample, h = calibration.height * supersample;
  cv::Mat pixels(w * h, 1, CV_64FC2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      pixels.at<cv::Vec2d>(y * w + x) =
          cv::Vec2d((x + 0.5) / supersample - 0.5, (y + 0.5) / supersample - 0.5);
    }
  }
  const cv::Mat K(3, 3, CV_64F, const_cast<double*>(calibration.K.data()));
  const cv::Mat D(1, static_cast<int>(calibration.D.size()), CV_64F,
                  const_cast<double*>(calibration.D.data()));
  cv::Mat normalized;
  cv::undistortPoints(
      pixels, normalized, K, calibration.D.empty() ? cv::Mat() : D, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  renderer.rays_C_.resize(static_cast<size_t>(w) * h);
  for (int i = 0; i < w * h; ++i) {
    const cv::Vec2d n = normalized.at<cv::Vec2d>(i);
    renderer.rays_C_[i] =
        Eigen::Vector3f(static_cast<float>(n[0]), static_cast<float>(n[1]), 1.0f).normalized();
  }
  renderer.tile_columns_ = (calibration.width + kTile - 1) / kTile;
  const int tile_rows = (calibration.height + kTile - 1) / kTile;
  for (int ty = 0; ty < tile_rows; ++ty) {
    for (int tx = 0; tx < renderer.tile_columns_; ++tx) {
      renderer.tiles_.push_back(renderer.ConeOfTile(tx, ty));
    }
  }
  return renderer;
}

// The tile's rays' mean direction, and the largest angle from it to any of them.
SceneRenderer::TileCone SceneRenderer::ConeOfTile(int tx, int ty) const {
  const int s = supersample_, row_rays = width_ * s;
  const int x1 = std::min(width_, (tx + 1) * kTile) * s,
            y1 = std::min(height_, (ty + 1) * kTile) * s;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = ty * kTile * s; y < y1; ++y) {
    for (int x = tx * kTile * s; x < x1; ++x) sum += rays_C_[y * row_rays + x].cast<double>();
  }
  TileCone cone{.axis_C = sum.normalized(), .half_angle_rad = 0};
  for (int y = ty * kTile * s; y < y1; ++y) {
    for (int x = tx * kTile * s; x < x1; ++x) {
      const double c =
          std::clamp(cone.axis_C.dot(rays_C_[y * row_rays + x].cast<double>()), -1.0, 1.0);
      cone.half_angle_rad = std::max(cone.half_angle_rad, std::acos(c));
    }
  }
  cone.half_angle_rad += 1e-5;  // the rays are floats.
  return cone;
}

std::vector<uint8_t> SceneRenderer::Render(const ShapeSet& world, const Eigen::Isometry3d& X_WC,
                                           const Lighting& lighting) const {
  std::vector<uint8_t> bgr(static_cast<size_t>(width_) * height_ * 3);
  const Eigen::Matrix3d R_WC = X_WC.linear();
  const Eigen::Vector3d p_WC = X_WC.translation();
  const int s = supersample_, row_rays = width_ * s;
  cv::parallel_for_(cv::Range(0, static_cast<int>(tiles_.size())), [&](const cv::Range& tiles) {
    for (int t = tiles.start; t < tiles.end; ++t) {
      const int tx = t % tile_columns_, ty = t / tile_columns_;
      const std::vector<int> shapes =
          world.ShapesInCone(p_WC, R_WC * tiles_[t].axis_C, tiles_[t].half_angle_rad);
      for (int y = ty * kTile; y < std::min(height_, (ty + 1) * kTile); ++y) {
        for (int x = tx * kTile; x < std::min(width_, (tx + 1) * kTile); ++x) {
          float sum[3] = {0, 0, 0};
          for (int sy = 0; sy < s; ++sy) {
            for (int sx = 0; sx < s; ++sx) {
              const Eigen::Vector3d d_W =
                  R_WC * rays_C_[(y * s + sy) * row_rays + x * s + sx].cast<double>();
              const std::optional<RayHit> hit =
                  world.CastAmong(p_WC, d_W, 1e-4, kMaxDistance, shapes);
              if (!hit) {
                for (int c = 0; c < 3; ++c) sum[c] += kSky[c];
                continue;
              }
              const Rgb color = Shade(*hit, d_W, lighting);
              sum[0] += color.b;
              sum[1] += color.g;
              sum[2] += color.r;
            }
          }
          uint8_t* out = &bgr[(static_cast<size_t>(y) * width_ + x) * 3];
          for (int c = 0; c < 3; ++c) out[c] = cv::saturate_cast<uint8_t>(sum[c] / (s * s));
        }
      }
    }
  });
  return bgr;
}

std::string SceneRenderer::EncodeJpeg(const std::vector<uint8_t>& bgr, int quality) const {
  const cv::Mat image(height_, width_, CV_8UC3, const_cast<uint8_t*>(bgr.data()));
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
  return std::string(jpeg.begin(), jpeg.end());
}

}  // namespace designate::hardware
