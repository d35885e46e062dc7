// The replay 3D sensor (driver "replay", kind fixed_3d): a recorded cloud from a PCD file (ascii,
// binary or binary_compressed; organised or not) with the sensor's pose in a named URDF frame. A
// sweep returns the whole recording, whatever the window, in lines of at most `points_per_line`
// points, each with the sensor pose at the sweep's time. Invalid (NaN) points are dropped. Its
// view is the smallest that holds the recording (geometry::EnclosingView), so a click outside
// what was recorded is refused before anything moves.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/replay/pcd_header.h"
#include "hardware_gateway/scan_lines.h"
#include "hardware_gateway/sensor_config.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

class ReplayRangeSensor final : public RangeSensor {
 public:
  ReplayRangeSensor(std::string id, std::string frame_id, int pose_link, Eigen::Isometry3d X_FS,
                    std::vector<Eigen::Vector3f> points, int points_per_line, RigContext& context)
      : view_(geometry::EnclosingView(points)),
        id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        pose_link_(pose_link),
        X_FS_(X_FS),
        points_(std::move(points)),
        points_per_line_(points_per_line),
        model_(context.model),
        joints_(context.joints),
        clock_(context.clock) {}

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  geometry::SensorKind kind() const override { return geometry::SensorKind::kFixed3d; }
  std::string mount_link() const override { return model_->link(pose_link_).name; }
  Eigen::Isometry3d X_LS() const override { return X_FS_; }
  const geometry::FieldOfView& view() const override { return view_; }
  SweepWindow DefaultWindow() const override { return {}; }

  absl::StatusOr<double> Sweep(const SweepWindow&,
                               const std::function<bool(ScanLine)>& on_line) override {
    std::unique_lock busy(sweeping_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("a scan of '", id_, "' is already running"));
    const JointSnapshot joints = joints_->Get();
    const Eigen::Isometry3d X_WS = model_->CalcLinkPose(pose_link_, joints.positions) * X_FS_;
    const auto header = [&] {
      return ScanLine{.stamp_ns = clock_->NowNs(), .X_WS = X_WS, .joints = joints};
    };
    if (!DeliverInLines(points_, points_per_line_, header, on_line))
      return absl::CancelledError("replay scan cancelled");
    return 0.0;
  }

 private:
  geometry::FieldOfView view_;
  std::string id_, frame_id_;
  int pose_link_;
  Eigen::Isometry3d X_FS_;
  std::vector<Eigen::Vector3f> points_;
  size_t points_per_line_;
  const robot_model::RobotModel* model_;
  JointStateStore* joints_;
  DeviceClock* clock_;
  std::mutex sweeping_;  // guards no data: one scan at a time (try_lock refuses a second).
};

absl::StatusOr<std::vector<Eigen::Vector3f>> LoadPcd(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return absl::NotFoundError(absl::StrCat("pcd_file '", path, "' does not exist"));
  }
  if (absl::Status s = CheckPcdFile(path); !s.ok()) return s;
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our error names the file instead.
  if (reader.read(path, blob) < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("pcd_file '", path, "' is not a readable PCD file"));
  }
  bool has_x = false, has_y = false, has_z = false;
  for (const auto& field : blob.fields) {
    has_x |= field.name == "x";
    has_y |= field.name == "y";
    has_z |= field.name == "z";
  }
  if (!has_x || !has_y || !has_z) {
    return absl::InvalidArgumentError(absl::StrCat("pcd_file '", path, "' has no x, y, z fields"));
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      points.emplace_back(p.x, p.y, p.z);
  }
  return points;
}

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeReplayRangeSensor(const config::ConfigNode& node,
                                                                   RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id", "driver", "frame_id", "kind", "pcd_file", "pose_frame",
                                       "xyz", "rpy", "points_per_line"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> id = node.String("id", "range_sensor");
  absl::StatusOr<std::string> frame_id = node.String("frame_id", "");
  absl::StatusOr<std::string> pcd_file = node.String("pcd_file", "");
  absl::StatusOr<std::string> pose_frame = node.String("pose_frame", "");
  absl::StatusOr<int> per_line = node.Int("points_per_line", 20000);
  for (const auto* v : {&id, &frame_id, &pcd_file}) {
    if (!v->ok()) return v->status();
    if ((*v)->empty())
      return node.Error("", "a replay range sensor needs id, frame_id and pcd_file");
  }
  if (!pose_frame.ok()) return pose_frame.status();
  if (!per_line.ok()) return per_line.status();
  if (*per_line < 1) return node.Error("points_per_line", "must be >= 1");
  const std::string frame =
      pose_frame->empty() ? context.model->link(context.model->root_link()).name : *pose_frame;
  absl::StatusOr<int> link = context.model->FindLink(frame);
  if (!link.ok())
    return node.Error("pose_frame", absl::StrCat("'", frame, "' is not a link of the URDF"));
  absl::StatusOr<geometry::SensorKind> kind = ReadSensorKind(
      node, geometry::SensorKind::kFixed3d, {geometry::SensorKind::kFixed3d}, *link, context);
  if (!kind.ok()) return kind.status();
  absl::StatusOr<Eigen::Isometry3d> X_FS = node.Pose("xyz", "rpy");
  if (!X_FS.ok()) return X_FS.status();
  absl::StatusOr<std::vector<Eigen::Vector3f>> points = LoadPcd(context.Resolve(*pcd_file));
  if (!points.ok()) return points.status();
  if (points->empty())
    return node.Error("pcd_file", absl::StrCat("'", *pcd_file, "' holds no valid point"));
  return std::make_unique<ReplayRangeSensor>(*id, *frame_id, *link, *X_FS, *std::move(points),
                                             *per_line, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(RangeSensor, "replay", MakeReplayRangeSensor);

}  // namespace designate::hardware
