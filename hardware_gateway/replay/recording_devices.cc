// The recorded-sequence drivers (driver "recording"): a camera showing a recording's colour
// frames and a fixed_3d sensor delivering its clouds, both played on the rig clock from the rig's
// playback start, so a click on the frame shown at stamp t is answered from the cloud of that
// frame (recording.h). Both sections name the recording and its options; the camera's and the
// sensor's frame_id is the recording camera's optical frame (a URDF link, or one added by
// robot.static_transforms).
#include <algorithm>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/replay/recording.h"
#include "hardware_gateway/scan_lines.h"
#include "hardware_gateway/sensor_config.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

constexpr size_t kPointsPerLine = 20000;
constexpr double kMaxWaitS = 5.0;  // a frame asked for further ahead is refused.

const std::vector<std::string> kRecordingKeys = {"recording", "camera_info_file", "depth_scale",
                                                 "rate_hz", "loop"};

std::vector<std::string> WithRecordingKeys(std::vector<std::string> keys) {
  keys.insert(keys.end(), kRecordingKeys.begin(), kRecordingKeys.end());
  return keys;
}

struct Common {
  std::string id, frame_id;
  int link = -1;
  std::unique_ptr<Recording> recording;
};

absl::StatusOr<Common> ReadCommon(const config::ConfigNode& node, RigContext& context,
                                  const std::string& default_id) {
  Common common;
  RecordingOptions options;
  absl::StatusOr<std::string> id = node.String("id", default_id);
  absl::StatusOr<std::string> frame_id = node.String("frame_id", "");
  absl::StatusOr<std::string> path = node.String("recording", "");
  absl::StatusOr<std::string> info = node.String("camera_info_file", "");
  for (const auto* v : {&id, &frame_id, &path, &info}) {
    if (!v->ok()) return v->status();
  }
  if (id->empty() || frame_id->empty() || path->empty())
    return node.Error("", "a recording device needs id, frame_id and recording");
  if (absl::Status s = node.ReadInRange({{"depth_scale", &options.depth_scale, 1e-6, 1e9},
                                         {"rate_hz", &options.rate_hz, 1e-3, 1000}});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<bool> loop = node.Bool("loop", options.loop);
  if (!loop.ok()) return loop.status();
  options.loop = *loop;
  absl::StatusOr<int> link = context.model->FindLink(*frame_id);
  if (!link.ok())
    return node.Error("frame_id", absl::StrCat("'", *frame_id, "' is not a link of the URDF"));
  options.path = context.Resolve(*path);
  options.camera_info_file = info->empty() ? "" : context.Resolve(*info);
  absl::StatusOr<std::unique_ptr<Recording>> recording = Recording::Open(options);
  if (!recording.ok()) {
    return absl::Status(recording.status().code(),
                        absl::StrCat(node.path(), ".recording: ", recording.status().message()));
  }
  common.id = *id;
  common.frame_id = *frame_id;
  common.link = *link;
  common.recording = *std::move(recording);
  return common;
}

class RecordingCamera final : public Camera {
 public:
  RecordingCamera(Common common, RigContext& context)
      : common_(std::move(common)),
        calibration_(*common_.recording->calibration()),
        start_ns_(context.PlaybackStartNs()),
        clock_(context.clock) {}

  const std::string& id() const override { return common_.id; }
  const std::string& frame_id() const override { return common_.frame_id; }
  const camera::CameraCalibration& calibration() const override { return calibration_; }
  double rate_hz() const override {
    return common_.recording->size() / common_.recording->period_s();
  }
  absl::StatusOr<CameraImage> Capture() override {
    const PlaybackPoint at = common_.recording->PlayingAt(start_ns_, clock_->NowNs());
    absl::StatusOr<std::shared_ptr<const RecordedFrame>> frame = common_.recording->Load(at.frame);
    if (!frame.ok()) return frame.status();
    return CameraImage{(*frame)->jpeg, calibration_.width, calibration_.height, at.stamp_ns};
  }

 private:
  Common common_;
  camera::CameraCalibration calibration_;
  int64_t start_ns_;
  DeviceClock* clock_;
};

class RecordingRangeSensor final : public RangeSensor {
 public:
  RecordingRangeSensor(Common common, geometry::FieldOfView view, RigContext& context)
      : common_(std::move(common)),
        view_(view),
        start_ns_(context.PlaybackStartNs()),
        model_(context.model),
        joints_(context.joints),
        clock_(context.clock) {}

  const std::string& id() const override { return common_.id; }
  const std::string& frame_id() const override { return common_.frame_id; }
  geometry::SensorKind kind() const override { return geometry::SensorKind::kFixed3d; }
  const geometry::FieldOfView& view() const override { return view_; }
  SweepWindow DefaultWindow() const override { return {}; }

  absl::StatusOr<double> Sweep(const SweepWindow& window,
                               const std::function<bool(ScanLine)>& on_line) override {
    std::unique_lock busy(sweeping_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("a scan of '", common_.id, "' is already running"));
    const int64_t now_ns = clock_->NowNs();
    if (window.not_before_ns > now_ns + static_cast<int64_t>(kMaxWaitS * 1e9)) {
      return absl::InvalidArgumentError(absl::StrCat("not_before_ns ", window.not_before_ns,
                                                     " is more than ", kMaxWaitS,
                                                     " s after the rig clock's ", now_ns));
    }
    // A past stamp: the frame that was showing then (it is recorded); else the next to start.
    const PlaybackPoint at =
        window.not_before_ns > 0 && window.not_before_ns <= now_ns
            ? common_.recording->PlayingAt(start_ns_, window.not_before_ns)
            : common_.recording->NextAt(start_ns_, std::max(now_ns, window.not_before_ns));
    const double wait_s = std::max<int64_t>(0, at.stamp_ns - now_ns) * 1e-9;
    clock_->Advance(wait_s);
    absl::StatusOr<std::shared_ptr<const RecordedFrame>> frame = common_.recording->Load(at.frame);
    if (!frame.ok()) return frame.status();
    const JointSnapshot joints = joints_->Get();
    const Eigen::Isometry3d X_WS = model_->CalcLinkPose(common_.link, joints.positions);
    const auto header = [&] {
      return ScanLine{.stamp_ns = at.stamp_ns, .X_WS = X_WS, .joints = joints};
    };
    if (!DeliverInLines((*frame)->p_SP_S, kPointsPerLine, header, on_line))
      return absl::CancelledError(absl::StrCat("the frame of '", common_.id, "' was cancelled"));
    return wait_s;
  }

 private:
  Common common_;
  geometry::FieldOfView view_;
  int64_t start_ns_;
  const robot_model::RobotModel* model_;
  JointStateStore* joints_;
  DeviceClock* clock_;
  std::mutex sweeping_;  // guards no data: one scan at a time (try_lock refuses a second).
};

/// The camera's frustum through its outer pixel edges (undistorted approximation), without a
/// calibration the first frame's angular extent; from the sensor out to a quarter (and half a
/// metre) beyond the first frame's farthest point: a segment behind the recorded surfaces was
/// looked at, so it counts as seen, and one past what the sensor reached was not.
absl::StatusOr<geometry::FieldOfView> RecordingView(const Recording& recording) {
  absl::StatusOr<std::shared_ptr<const RecordedFrame>> first = recording.Load(0);
  if (!first.ok()) return first.status();
  geometry::FieldOfView view = geometry::EnclosingView((*first)->p_SP_S);
  if (!view.Valid()) return absl::InvalidArgumentError("its first frame holds no valid point");
  view.min_range_m = 0;
  view.max_range_m = 1.25 * view.max_range_m + 0.5;
  if (!recording.calibration()) return view;
  const camera::CameraCalibration& c = *recording.calibration();
  const double fx = c.K[0], cx = c.K[2], fy = c.K[4], cy = c.K[5];
  view.axes = geometry::FieldOfView::Axes::kOptical;
  view.horizontal_min_rad = std::atan((-0.5 - cx) / fx);
  view.horizontal_max_rad = std::atan((c.width - 0.5 - cx) / fx);
  view.vertical_min_rad = std::atan((-0.5 - cy) / fy);
  view.vertical_max_rad = std::atan((c.height - 0.5 - cy) / fy);
  if (!view.Valid()) return absl::InvalidArgumentError("the principal point is outside the image");
  return view;
}

absl::StatusOr<std::unique_ptr<Camera>> MakeRecordingCamera(const config::ConfigNode& node,
                                                            RigContext& context) {
  if (absl::Status s = node.CheckKeys(WithRecordingKeys({"id", "driver", "frame_id"})); !s.ok())
    return s;
  absl::StatusOr<Common> common = ReadCommon(node, context, "");
  if (!common.ok()) return common.status();
  if (!common->recording->has_colour() || !common->recording->calibration()) {
    return node.Error("recording",
                      "holds no colour image with a calibration, so it cannot be a "
                      "camera (an unorganised or colourless cloud)");
  }
  return std::make_unique<RecordingCamera>(*std::move(common), context);
}

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeRecordingRangeSensor(
    const config::ConfigNode& node, RigContext& context) {
  if (absl::Status s = node.CheckKeys(WithRecordingKeys({"id", "driver", "frame_id", "kind"}));
      !s.ok()) {
    return s;
  }
  absl::StatusOr<Common> common = ReadCommon(node, context, "recording");
  if (!common.ok()) return common.status();
  absl::StatusOr<geometry::SensorKind> kind =
      ReadSensorKind(node, geometry::SensorKind::kFixed3d, {geometry::SensorKind::kFixed3d},
                     common->link, context);
  if (!kind.ok()) return kind.status();
  absl::StatusOr<geometry::FieldOfView> view = RecordingView(*common->recording);
  if (!view.ok()) return node.Error("recording", std::string(view.status().message()));
  return std::make_unique<RecordingRangeSensor>(*std::move(common), *view, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(Camera, "recording", MakeRecordingCamera);
DESIGNATE_REGISTER_DRIVER(RangeSensor, "recording", MakeRecordingRangeSensor);

}  // namespace designate::hardware
