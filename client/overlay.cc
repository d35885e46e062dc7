#include "client/overlay.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"

namespace designate::client {
namespace {

enum class Style { kCross, kRing, kDot, kDiamond };

void Marker(cv::Mat& image, const cv::Point2d& p, const cv::Scalar& color, const std::string& label,
            Style style) {
  const cv::Point c(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  cv::Point at;
  switch (style) {
    case Style::kCross:
      cv::drawMarker(image, c, color, cv::MARKER_CROSS, 28, 2, cv::LINE_AA);
      at = c + cv::Point(16, 26);
      break;
    case Style::kRing:
      cv::circle(image, c, 9, color, 2, cv::LINE_AA);
      at = c + cv::Point(14, 6);
      break;
    case Style::kDot:
      cv::circle(image, c, 5, color, 2, cv::LINE_AA);
      at = c + cv::Point(14, -14);
      break;
    case Style::kDiamond:
      cv::drawMarker(image, c, color, cv::MARKER_DIAMOND, 16, 2, cv::LINE_AA);
      at = c + cv::Point(-130, -14);
      break;
  }
  // The POIs lie on the clicked ray, so they often share a pixel: their labels go apart.
  cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, color, 1, cv::LINE_AA);
}

// The segment a-b (in the camera frame) drawn in `pieces` steps, each projected; the part
// closer than `kNear` in front of the camera is cut off. Returns whether any of it was drawn.
bool ProjectedSegment(cv::Mat& image, const camera::CameraModel& camera, const Eigen::Vector3d& a_C,
                      const Eigen::Vector3d& b_C, const cv::Scalar& color, int thickness) {
  constexpr double kNear = 0.05;  // m.
  constexpr int kPieces = 16;     // lens distortion bends straight lines.
  bool drawn = false;
  for (int k = 0; k < kPieces; ++k) {
    Eigen::Vector3d p = a_C + (b_C - a_C) * (k / double(kPieces));
    Eigen::Vector3d q = a_C + (b_C - a_C) * ((k + 1) / double(kPieces));
    if (p.z() < kNear && q.z() < kNear) continue;
    if (p.z() < kNear) p = q + (p - q) * ((q.z() - kNear) / (q.z() - p.z()));
    if (q.z() < kNear) q = p + (q - p) * ((p.z() - kNear) / (p.z() - q.z()));
    absl::StatusOr<Eigen::Vector2d> u = camera.Project(p), v = camera.Project(q);
    if (!u.ok() || !v.ok()) continue;
    cv::line(image, cv::Point2d(u->x(), u->y()), cv::Point2d(v->x(), v->y()), color, thickness,
             cv::LINE_AA);
    drawn = true;
  }
  return drawn;
}

Eigen::Vector3d Of(const v1::Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

void DrawClick(cv::Mat& image, const v1::Pixel& clicked) {
  Marker(image, {clicked.u(), clicked.v()}, cv::Scalar(255, 255, 255), "clicked", Style::kCross);
}

void DrawPois(cv::Mat& image, const v1::DesignateResult& result) {
  absl::StatusOr<camera::CameraModel> camera = wire::CameraModelFromProto(result.camera_info());
  absl::StatusOr<Eigen::Isometry3d> X_BC =
      wire::FromProto(result.camera_pose().transform(), "camera_pose");
  if (!camera.ok() || !X_BC.ok()) return;
  const Eigen::Isometry3d X_CB = X_BC->inverse();
  struct Point {
    bool present;
    Eigen::Vector3d p_B;
    cv::Scalar color;
    const char* label;
    Style style;
  };
  auto of = [](const v1::PointStamped& p) {
    return Eigen::Vector3d(p.point().x(), p.point().y(), p.point().z());
  };
  const auto& g = result.goal_pose().position();
  for (const Point& poi : {Point{result.estimated_poi().has_point(), of(result.estimated_poi()),
                                 cv::Scalar(0, 200, 255), "estimate", Style::kRing},
                           Point{result.refined_poi().has_point(), of(result.refined_poi()),
                                 cv::Scalar(0, 255, 0), "refined POI", Style::kDot},
                           Point{result.has_goal_pose(), Eigen::Vector3d(g.x(), g.y(), g.z()),
                                 cv::Scalar(255, 160, 0), "goal", Style::kDiamond}}) {
    if (!poi.present) continue;
    const Eigen::Vector3d p_C = X_CB * poi.p_B;
    absl::StatusOr<Eigen::Vector2d> px = camera->Project(p_C);
    if (!px.ok()) continue;
    Marker(image, {px->x(), px->y()}, poi.color,
           absl::StrFormat("%s %.2f m", poi.label, p_C.norm()), poi.style);
  }
}

void DrawApproach(cv::Mat& image, const v1::DesignateResult& result) {
  const v1::Approach& approach = result.approach();
  if (approach.outline_size() < 3) return;
  absl::StatusOr<camera::CameraModel> camera = wire::CameraModelFromProto(result.camera_info());
  absl::StatusOr<Eigen::Isometry3d> X_BC =
      wire::FromProto(result.camera_pose().transform(), "camera_pose");
  if (!camera.ok() || !X_BC.ok()) return;
  const Eigen::Isometry3d X_CB = X_BC->inverse();
  const cv::Scalar kRoute(255, 200, 0), kStand(255, 255, 0);
  for (int i = 0; i + 1 < approach.route_size(); ++i) {
    ProjectedSegment(image, *camera, X_CB * Of(approach.route(i)), X_CB * Of(approach.route(i + 1)),
                     kRoute, 1);
  }
  bool drawn = false;
  Eigen::Vector3d centre_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < approach.outline_size(); ++i) {
    const Eigen::Vector3d a_B = Of(approach.outline(i));
    const Eigen::Vector3d b_B = Of(approach.outline((i + 1) % approach.outline_size()));
    drawn |= ProjectedSegment(image, *camera, X_CB * a_B, X_CB * b_B, kStand, 2);
    centre_B += a_B / approach.outline_size();
  }
  if (!drawn) {  // below or beside the view (a short drive ahead): said in words instead.
    const std::string text =
        absl::StrFormat("the base would stand %.2f m forward, %.2f m left (out of view)",
                        approach.forward_m(), approach.left_m());
    const cv::Point at(10, image.rows - 36);
    cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 4,
                cv::LINE_AA);
    cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, kStand, 1, cv::LINE_AA);
    return;
  }
  if (absl::StatusOr<Eigen::Vector2d> px = camera->Project(X_CB * centre_B); px.ok()) {
    Marker(image, {px->x(), px->y()}, kStand,
           absl::StrFormat("stand here (%.1f m, %.1f s)", approach.distance_m(),
                           approach.drive_time_s()),
           Style::kCross);
  }
}

void DrawReach(cv::Mat& image, const v1::ReachView& view) {
  const int columns = static_cast<int>(view.columns()), rows = static_cast<int>(view.rows());
  if (image.empty() || columns <= 0 || rows <= 0 || view.cells_size() != columns * rows) return;
  const auto cell = [&](int c, int r) {
    return cv::Rect(cv::Point(c * image.cols / columns, r * image.rows / rows),
                    cv::Point((c + 1) * image.cols / columns, (r + 1) * image.rows / rows));
  };
  const auto at = [&](int c, int r) {
    return c < 0 || r < 0 || c >= columns || r >= rows ? v1::REACH_UNSPECIFIED
                                                       : view.cells(r * columns + c);
  };
  // Reachable now: a clear green tint, outlined. After an approach (with a base, often most of
  // the ground in view): a faint blue one, so the video stays legible.
  const cv::Scalar kNow(60, 220, 60), kAfter(230, 140, 40);
  cv::Mat now = image.clone(), after = image.clone();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      if (at(c, r) == v1::REACH_NOW) cv::rectangle(now, cell(c, r), kNow, cv::FILLED);
      if (at(c, r) == v1::REACH_AFTER_APPROACH)
        cv::rectangle(after, cell(c, r), kAfter, cv::FILLED);
    }
  }
  cv::addWeighted(after, 0.12, image, 0.88, 0.0, image);
  cv::Mat mixed;
  cv::addWeighted(now, 0.35, image, 0.65, 0.0, mixed);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      if (at(c, r) == v1::REACH_NOW) mixed(cell(c, r)).copyTo(image(cell(c, r)));
    }
  }
  // The edge of the reachable part: a line where a NOW cell meets one that is not.
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      if (at(c, r) != v1::REACH_NOW) continue;
      const cv::Rect b = cell(c, r);
      if (at(c, r - 1) != v1::REACH_NOW) cv::line(image, b.tl(), {b.br().x, b.y}, kNow, 2);
      if (at(c, r + 1) != v1::REACH_NOW) cv::line(image, {b.x, b.br().y}, b.br(), kNow, 2);
      if (at(c - 1, r) != v1::REACH_NOW) cv::line(image, b.tl(), {b.x, b.br().y}, kNow, 2);
      if (at(c + 1, r) != v1::REACH_NOW) cv::line(image, {b.br().x, b.y}, b.br(), kNow, 2);
    }
  }
}

void DrawBanner(cv::Mat& image, const std::string& text, const cv::Scalar& background, int row) {
  const int top = 30 * row;
  cv::rectangle(image, cv::Rect(0, top, image.cols, 30), background, cv::FILLED);
  cv::putText(image, text, cv::Point(8, top + 21), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

std::string DescribeResult(const v1::DesignateResult& result) {
  return absl::StrFormat("designation %s  ik %s  path %d points  %s", result.designation_id(),
                         result.ik_mode(), result.path().points_size(),
                         result.executed() ? "EXECUTED" : "plan only");
}

}  // namespace designate::client
