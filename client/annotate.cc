#include "client/annotate.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "libs/hardware_gateway/image_codec.h"
#include "libs/perception/camera_model.h"

namespace designate::client {
namespace {

absl::StatusOr<perception::CameraModel> ModelOf(const v1::CameraInfo& info) {
  perception::CameraCalibration c;
  c.width = static_cast<int>(info.width());
  c.height = static_cast<int>(info.height());
  c.distortion_model = info.distortion_model();
  c.D.assign(info.d().begin(), info.d().end());
  if (info.k_size() == 9) std::copy(info.k().begin(), info.k().end(), c.K.begin());
  return perception::CameraModel::Create(c);
}

Eigen::Isometry3d PoseOf(const v1::Transform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t.translation().x(), t.translation().y(), t.translation().z());
  X.linear() = Eigen::Quaterniond(t.rotation().w(), t.rotation().x(), t.rotation().y(), t.rotation().z())
                   .normalized()
                   .toRotationMatrix();
  return X;
}

void Marker(cv::Mat& image, const cv::Point2d& p, const cv::Scalar& color, const std::string& label, int style) {
  const cv::Point c(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  if (style == 0) {
    cv::drawMarker(image, c, color, cv::MARKER_CROSS, 28, 2, cv::LINE_AA);
  } else {
    cv::circle(image, c, style == 1 ? 9 : 5, color, 2, cv::LINE_AA);
  }
  // Both POIs lie on the clicked ray, so they often share a pixel: their labels go apart.
  const cv::Point at = c + (style == 0 ? cv::Point(16, 26) : style == 1 ? cv::Point(14, 6) : cv::Point(14, -14));
  cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, color, 1, cv::LINE_AA);
}

}  // namespace

absl::StatusOr<std::string> AnnotateDesignation(const std::string& jpeg, const v1::Pixel& clicked,
                                                const v1::DesignateResult& result, const std::string& file_name) {
  const cv::Mat raw(1, static_cast<int>(jpeg.size()), CV_8U, const_cast<char*>(jpeg.data()));
  cv::Mat image = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (image.empty()) return absl::InvalidArgumentError("the frame does not decode");
  Marker(image, {clicked.u(), clicked.v()}, cv::Scalar(255, 255, 255), "clicked", 0);
  absl::StatusOr<perception::CameraModel> camera = ModelOf(result.camera_info());
  if (camera.ok()) {
    const Eigen::Isometry3d X_CB = PoseOf(result.camera_pose().transform()).inverse();
    struct Poi {
      const v1::PointStamped& point;
      cv::Scalar color;
      const char* label;
      int style;
    };
    for (const Poi& poi : {Poi{result.estimated_poi(), cv::Scalar(0, 200, 255), "estimate", 1},
                           Poi{result.refined_poi(), cv::Scalar(0, 255, 0), "refined POI", 2}}) {
      if (!poi.point.has_point()) continue;
      const Eigen::Vector3d p_B(poi.point.point().x(), poi.point.point().y(), poi.point.point().z());
      const Eigen::Vector3d p_C = X_CB * p_B;
      absl::StatusOr<Eigen::Vector2d> px = camera->Project(p_C);
      if (px.ok()) {
        Marker(image, {px->x(), px->y()}, poi.color, absl::StrFormat("%s %.2f m", poi.label, p_C.norm()), poi.style);
      }
    }
  }
  const std::string banner = absl::StrFormat(
      "designation %s  ik %s  path %d points  %s", result.designation_id(), result.ik_mode(),
      result.path().points_size(), result.executed() ? "EXECUTED" : "plan only");
  cv::rectangle(image, cv::Rect(0, 0, image.cols, 30), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(image, banner, cv::Point(8, 21), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  std::vector<uint8_t> png;
  cv::imencode(".png", image, png);
  return hardware::EncodeForFile(std::string(png.begin(), png.end()), file_name);
}

}  // namespace designate::client
