#include "libs/camera/camera_model.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace designate::camera {
namespace {

size_t CoefficientCount(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  return 0;
}

Eigen::Matrix3d Matrix3(const std::array<double, 9>& m) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data());
}

bool AllFinite(const CameraCalibration& c) {
  auto finite = [](const auto& values) {
    for (double v : values) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  };
  return finite(c.D) && finite(c.K) && finite(c.R) && finite(c.P);
}

}  // namespace

absl::StatusOr<CameraModel> CameraModel::Create(const CameraCalibration& calibration) {
  CameraCalibration c = calibration;
  if (c.width <= 0 || c.height <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("image size must be positive, got ", c.width, "x", c.height));
  }
  const size_t expected = CoefficientCount(c.distortion_model);
  if (expected == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("distortion model '", c.distortion_model,
                     "' is not plumb_bob, rational_polynomial or equidistant"));
  }
  if (c.D.empty()) c.D.assign(expected, 0.0);
  if (c.D.size() != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat(c.distortion_model, " needs ", expected, " coefficients, got ", c.D.size()));
  }
  if (!AllFinite(c)) {
    return absl::InvalidArgumentError(
        absl::StrCat("calibration has a value that is not finite (K: ", absl::StrJoin(c.K, " "),
                     "; D: ", absl::StrJoin(c.D, " "), ")"));
  }
  if (c.K[0] <= 0 || c.K[4] <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("focal lengths must be positive, got fx ", c.K[0], " fy ", c.K[4]));
  }
  const Eigen::Matrix3d R = Matrix3(c.R);
  if (!(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0) {
    return absl::InvalidArgumentError("R is not a rotation matrix");
  }
  if (std::all_of(c.P.begin(), c.P.end(), [](double v) { return v == 0.0; })) {
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) c.P[4 * r + k] = c.K[3 * r + k];
    }
  }
  if (c.P[0] <= 0 || c.P[5] <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("P's focal lengths must be positive, got ", c.P[0], " and ", c.P[5]));
  }
  return CameraModel(std::move(c));
}

Eigen::Vector2d CameraModel::Distort(const Eigen::Vector2d& normalized) const {
  const cv::Matx33d K(calibration_.K.data());
  std::vector<cv::Point3d> points = {cv::Point3d(normalized.x(), normalized.y(), 1.0)};
  std::vector<cv::Point2d> pixels;
  const cv::Vec3d zero(0, 0, 0);
  if (calibration_.distortion_model == "equidistant") {
    cv::fisheye::projectPoints(points, pixels, zero, zero, K, calibration_.D);
  } else {
    cv::projectPoints(points, zero, zero, K, calibration_.D, pixels);
  }
  return Eigen::Vector2d(pixels[0].x, pixels[0].y);
}

absl::StatusOr<Eigen::Vector3d> CameraModel::PixelToRay(const Eigen::Vector2d& px,
                                                        ImageKind kind) const {
  if (!px.allFinite() || px.x() < -0.5 || px.y() < -0.5 || px.x() >= width() - 0.5 ||
      px.y() >= height() - 0.5) {
    return absl::InvalidArgumentError(absl::StrCat(
        "pixel (", px.x(), ", ", px.y(), ") is outside the ", width(), "x", height(), " image"));
  }
  const auto& P = calibration_.P;
  if (kind == ImageKind::kRectified) {
    const Eigen::Vector3d ray_rect((px.x() - P[2] - P[3]) / P[0], (px.y() - P[6] - P[7]) / P[5],
                                   1.0);
    return Eigen::Vector3d((Matrix3(calibration_.R).transpose() * ray_rect).normalized());
  }
  // OpenCV's estimate of the normalised coordinates, then Gauss-Newton on Distort(x) = px.
  const cv::Matx33d K(calibration_.K.data());
  std::vector<cv::Point2d> in = {cv::Point2d(px.x(), px.y())}, out;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12);
  if (calibration_.distortion_model == "equidistant") {
    cv::fisheye::undistortPoints(in, out, K, calibration_.D, cv::noArray(), cv::noArray(),
                                 criteria);
  } else {
    cv::undistortPoints(in, out, K, calibration_.D, cv::noArray(), cv::noArray(), criteria);
  }
  Eigen::Vector2d x(out[0].x, out[0].y);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d residual = Distort(x) - px;
    if (residual.norm() < 1e-10) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (Distort(x + Eigen::Vector2d(h, 0)) - Distort(x)) / h;
    J.col(1) = (Distort(x + Eigen::Vector2d(0, h)) - Distort(x)) / h;
    x -= J.partialPivLu().solve(residual);
  }
  return Eigen::Vector3d(Eigen::Vector3d(x.x(), x.y(), 1.0).normalized());
}

absl::StatusOr<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& p_C,
                                                     ImageKind kind) const {
  if (!p_C.allFinite() || p_C.z() <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("point (", p_C.x(), ", ", p_C.y(), ", ", p_C.z(),
                                                   ") is not in front of the camera"));
  }
  if (kind == ImageKind::kRectified) {
    const Eigen::Vector3d p_rect = Matrix3(calibration_.R) * p_C;
    const auto& P = calibration_.P;
    const double w = P[8] * p_rect.x() + P[9] * p_rect.y() + P[10] * p_rect.z() + P[11];
    return Eigen::Vector2d((P[0] * p_rect.x() + P[1] * p_rect.y() + P[2] * p_rect.z() + P[3]) / w,
                           (P[4] * p_rect.x() + P[5] * p_rect.y() + P[6] * p_rect.z() + P[7]) / w);
  }
  return Distort(Eigen::Vector2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
}

}  // namespace designate::camera
