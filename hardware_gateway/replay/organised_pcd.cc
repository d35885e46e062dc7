#include "hardware_gateway/replay/organised_pcd.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "absl/strings/str_cat.h"

namespace designate::hardware {

absl::StatusOr<OrganisedCloud> OrganiseInCamera(const camera::CameraModel& camera,
                                                const std::vector<Eigen::Vector3f>& p_CP_C,
                                                const cv::Mat& bgr) {
  if (bgr.cols != camera.width() || bgr.rows != camera.height() || bgr.type() != CV_8UC3) {
    return absl::InvalidArgumentError(absl::StrCat("the image is ", bgr.cols, "x", bgr.rows,
                                                   ", the camera ", camera.width(), "x",
                                                   camera.height()));
  }
  OrganisedCloud cloud;
  cloud.width = camera.width();
  cloud.height = camera.height();
  cloud.bgr = bgr.clone();
  const size_t pixels = static_cast<size_t>(cloud.width) * cloud.height;
  cloud.p_CP_C.assign(pixels, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  std::vector<float> nearest(pixels, std::numeric_limits<float>::infinity());
  for (const Eigen::Vector3f& p : p_CP_C) {
    if (!p.allFinite() || p.z() <= 0) continue;
    absl::StatusOr<Eigen::Vector2d> px = camera.Project(p.cast<double>());
    if (!px.ok()) continue;
    const long col = std::lround(px->x()), row = std::lround(px->y());
    if (col < 0 || row < 0 || col >= cloud.width || row >= cloud.height) continue;
    const size_t at = static_cast<size_t>(row) * cloud.width + col;
    const float range = p.norm();
    if (range >= nearest[at]) continue;
    if (!std::isfinite(nearest[at])) ++cloud.points_kept;
    nearest[at] = range;
    cloud.p_CP_C[at] = p;
  }
  return cloud;
}

absl::Status WriteColourPcd(const std::string& path, const OrganisedCloud& cloud) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return absl::PermissionDeniedError(absl::StrCat("cannot write '", path, "'"));
  out << "# .PCD v0.7 - written by designate-cli record\nVERSION 0.7\nFIELDS x y z rgb\n"
         "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH "
      << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << cloud.p_CP_C.size() << "\nDATA binary\n";
  for (int row = 0; row < cloud.height; ++row) {
    for (int col = 0; col < cloud.width; ++col) {
      const Eigen::Vector3f& p = cloud.p_CP_C[static_cast<size_t>(row) * cloud.width + col];
      const cv::Vec3b c = cloud.bgr.at<cv::Vec3b>(row, col);
      const uint32_t rgb = (uint32_t{c[2]} << 16) | (uint32_t{c[1]} << 8) | c[0];
      float packed;
      std::memcpy(&packed, &rgb, 4);
      out.write(reinterpret_cast<const char*>(p.data()), 12);
      out.write(reinterpret_cast<const char*>(&packed), 4);
    }
  }
  if (!out) return absl::DataLossError(absl::StrCat("writing '", path, "' failed"));
  return absl::OkStatus();
}

}  // namespace designate::hardware
