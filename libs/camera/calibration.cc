#include "libs/camera/calibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "libs/camera/image_codec_cv.h"
#include "libs/geometry/guarded.h"

namespace designate::camera {

static absl::StatusOr<CalibrationResult> CalibrateCameraUnguarded(
    const std::vector<std::pair<std::string, std::string>>& images,
    const CheckerboardPattern& pattern, const std::string& camera_name) {
  if (pattern.inner_cols < 2 || pattern.inner_rows < 2 || !(pattern.square_m > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the pattern needs at least 2x2 inner corners and a square > 0 m, got ",
                     pattern.inner_cols, "x", pattern.inner_rows, " and ", pattern.square_m, " m"));
  }
  const cv::Size board(pattern.inner_cols, pattern.inner_rows);
  std::vector<cv::Point3f> model;
  for (int r = 0; r < pattern.inner_rows; ++r) {
    for (int c = 0; c < pattern.inner_cols; ++c) {
      model.emplace_back(static_cast<float>(c * pattern.square_m),
                         static_cast<float>(r * pattern.square_m), 0.0f);
    }
  }
  CalibrationResult result;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const auto& [name, bytes] : images) {
    const cv::Mat gray = DecodeImage(bytes, ImageColor::kGray);
    if (gray.empty())
      return absl::InvalidArgumentError(
          absl::StrCat("image '", name, "' is not a PNG or JPEG image"));
    if (size.area() == 0) size = gray.size();
    if (gray.size() != size) {
      return absl::InvalidArgumentError(absl::StrCat("image '", name, "' is ", gray.cols, "x",
                                                     gray.rows, ", the first was ", size.width, "x",
                                                     size.height));
    }
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(gray, board, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      result.skipped.push_back(absl::StrCat(name, ": pattern not found"));
      continue;
    }
    cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
    image_points.push_back(std::move(corners));
  }
  if (image_points.size() < 3) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the ", pattern.inner_cols, "x", pattern.inner_rows, " pattern was found in ",
        image_points.size(), " of ", images.size(), " images; calibration needs at least 3"));
  }
  const std::vector<std::vector<cv::Point3f>> object_points(image_points.size(), model);
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rms_reprojection_px =
      cv::calibrateCamera(object_points, image_points, size, K, D, rvecs, tvecs);
  result.images_used = static_cast<int>(image_points.size());
  camera::CameraCalibration& c = result.camera.calibration;
  result.camera.camera_name = camera_name;
  c.width = size.width;
  c.height = size.height;
  c.distortion_model = "plumb_bob";
  for (int i = 0; i < 9; ++i) c.K[i] = K.at<double>(i / 3, i % 3);
  c.D.assign(D.begin<double>(), D.end<double>());
  c.D.resize(5, 0.0);
  c.P = {c.K[0], c.K[1], c.K[2], 0, c.K[3], c.K[4], c.K[5], 0, 0, 0, 1, 0};
  return result;
}

absl::StatusOr<CalibrationResult> CalibrateCamera(
    const std::vector<std::pair<std::string, std::string>>& images,
    const CheckerboardPattern& pattern, const std::string& camera_name) {
  return geometry::Guarded("OpenCV",
                           [&] { return CalibrateCameraUnguarded(images, pattern, camera_name); });
}

}  // namespace designate::camera
