// The simulated frame 3D sensors: "sim_rgbd", a structured-light RGB-D camera's depth, and
// "sim_lidar3d", a spinning multi-beam lidar (models in depth_models.h). Either is fixed to a
// link (kind fixed_3d) or carried by the pan-tilt unit (pointed_3d: a sweep first points the PTU
// at the window's centre). A sweep takes one frame that starts now: the device time is the PTU's
// move plus one frame period, and the frame's points come in lines of at most 20000, each with
// the sensor pose and joints of the frame's time. The robot's own links are in the world, so they
// show in the frame as they would on the robot.
#include <atomic>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/scan_lines.h"
#include "hardware_gateway/sensor_config.h"
#include "hardware_gateway/sim/depth_models.h"
#include "hardware_gateway/sim/sim_world.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

constexpr size_t kPointsPerLine = 20000;

using FrameFn = std::function<std::vector<Eigen::Vector3f>(const ShapeSet&,
                                                           const Eigen::Isometry3d&, uint64_t)>;

struct FrameSensorSpec {
  std::string id, frame_id;
  int sensor_link = -1;
  geometry::SensorKind kind = geometry::SensorKind::kFixed3d;
  geometry::FieldOfView view;
  double rate_hz = 30;
  SweepWindow default_window;
};

class SimFrameSensor final : public RangeSensor {
 public:
  SimFrameSensor(FrameSensorSpec spec, FrameFn frame, SimWorld* world, RigContext& context)
      : spec_(std::move(spec)),
        frame_(std::move(frame)),
        seed_(context.seed),
        world_(world),
        pan_tilt_(context.pan_tilt),
        gate_(context.gate),
        clock_(context.clock) {}

  const std::string& id() const override { return spec_.id; }
  const std::string& frame_id() const override { return spec_.frame_id; }
  geometry::SensorKind kind() const override { return spec_.kind; }
  const geometry::FieldOfView& view() const override { return spec_.view; }
  SweepWindow DefaultWindow() const override { return spec_.default_window; }

  absl::StatusOr<double> Sweep(const SweepWindow& window,
                               const std::function<bool(ScanLine)>& on_line) override {
    std::unique_lock busy(sweeping_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("a scan of '", spec_.id, "' is already running"));
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    double device_s = 0;
    if (spec_.kind == geometry::SensorKind::kPointed3d) {
      absl::StatusOr<double> aim =
          pan_tilt_->MoveTo(window.pan, 0.5 * (window.tilt_min + window.tilt_max));
      if (!aim.ok()) return aim.status();
      device_s += *aim;
    }
    const JointSnapshot joints = world_->joints().Get();
    const int64_t stamp_ns = clock_->NowNs();
    const Eigen::Isometry3d X_WS =
        world_->model().CalcLinkPose(spec_.sensor_link, joints.positions);
    const std::vector<Eigen::Vector3f> points =
        frame_(world_->At(joints.positions), X_WS, seed_ * 0x9E3779B97F4A7C15ULL + frames_++);
    const double frame_s = 1.0 / spec_.rate_hz;
    clock_->Advance(frame_s);
    device_s += frame_s;
    const auto header = [&] {
      return ScanLine{.stamp_ns = stamp_ns, .X_WS = X_WS, .joints = joints};
    };
    if (!DeliverInLines(points, kPointsPerLine, header, on_line))
      return absl::CancelledError(absl::StrCat("the frame of '", spec_.id, "' was cancelled"));
    return device_s;
  }

 private:
  FrameSensorSpec spec_;
  FrameFn frame_;
  uint64_t seed_;
  SimWorld* world_;
  PanTilt* pan_tilt_;
  MotionGate* gate_;
  DeviceClock* clock_;
  std::mutex sweeping_;  // guards no data: one scan at a time (try_lock refuses a second).
  std::atomic<uint64_t> frames_{0};
};

// id, frame_id, kind and rate, shared by both drivers.
absl::StatusOr<FrameSensorSpec> ReadSpec(const config::ConfigNode& node, RigContext& context,
                                         const std::string& default_id, double default_rate_hz) {
  absl::StatusOr<SensorMount> mount =
      ReadSensorMount(node, default_id, geometry::SensorKind::kFixed3d,
                      {geometry::SensorKind::kFixed3d, geometry::SensorKind::kPointed3d,
                       geometry::SensorKind::kContinuous3d},
                      context);
  if (!mount.ok()) return mount.status();
  absl::StatusOr<double> rate = node.InRange("rate_hz", default_rate_hz, 0.1, 1000);
  if (!rate.ok()) return rate.status();
  FrameSensorSpec spec;
  spec.id = mount->id;
  spec.frame_id = mount->frame_id;
  spec.sensor_link = mount->link;
  spec.kind = mount->kind;
  spec.rate_hz = *rate;
  if (spec.kind == geometry::SensorKind::kPointed3d) {
    const PanTiltState now = context.pan_tilt->State();
    spec.default_window = {now.pan, now.tilt, now.tilt};
  }
  return spec;
}

// The depth image's pinhole intrinsics: width..cy, or a camera_info_file without distortion.
absl::Status ReadIntrinsics(const config::ConfigNode& node, RigContext& context,
                            DepthCameraOptions* o) {
  absl::StatusOr<std::string> info_file = node.String("camera_info_file", "");
  if (!info_file.ok()) return info_file.status();
  if (!info_file->empty()) {
    absl::StatusOr<camera::NamedCalibration> named =
        camera::LoadCameraInfoYaml(context.Resolve(*info_file));
    if (!named.ok()) return node.Error("camera_info_file", std::string(named.status().message()));
    const camera::CameraCalibration& c = named->calibration;
    for (double d : c.D) {
      if (d != 0) {
        return node.Error("camera_info_file",
                          "a depth image is rectified: its distortion must be all zero");
      }
    }
    *o = DepthCameraOptions{.width = c.width,
                            .height = c.height,
                            .fx = c.K[0],
                            .fy = c.K[4],
                            .cx = c.K[2],
                            .cy = c.K[5]};
    return absl::OkStatus();
  }
  absl::StatusOr<int> width = node.Int("width", o->width);
  absl::StatusOr<int> height = node.Int("height", o->height);
  if (!width.ok()) return width.status();
  if (!height.ok()) return height.status();
  if (*width < 2 || *width > 4096) return node.Error("width", "must be in 2..4096");
  if (*height < 2 || *height > 4096) return node.Error("height", "must be in 2..4096");
  o->width = *width;
  o->height = *height;
  o->cx = (o->width - 1) / 2.0;
  o->cy = (o->height - 1) / 2.0;
  return node.ReadInRange({{"fx", &o->fx, 1, 1e5},
                           {"fy", &o->fy, 1, 1e5},
                           {"cx", &o->cx, -1e4, 1e4},
                           {"cy", &o->cy, -1e4, 1e4}});
}

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeSimRgbd(const config::ConfigNode& node,
                                                         RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id",
                                       "driver",
                                       "frame_id",
                                       "kind",
                                       "rate_hz",
                                       "width",
                                       "height",
                                       "fx",
                                       "fy",
                                       "cx",
                                       "cy",
                                       "camera_info_file",
                                       "min_range_m",
                                       "max_range_m",
                                       "axial_noise_per_m",
                                       "baseline_m",
                                       "disparity_step_px",
                                       "max_incidence_deg",
                                       "edge_jump_ratio",
                                       "dropout"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<FrameSensorSpec> spec = ReadSpec(node, context, "depth_camera", 30);
  if (!spec.ok()) return spec.status();
  DepthCameraOptions o;
  if (absl::Status s = ReadIntrinsics(node, context, &o); !s.ok()) return s;
  double incidence_deg = o.max_incidence_rad * 180 / M_PI;
  if (absl::Status s = node.ReadInRange({{"min_range_m", &o.min_range_m, 0, 100},
                                         {"max_range_m", &o.max_range_m, 0.01, 100},
                                         {"axial_noise_per_m", &o.axial_noise_per_m, 0, 1},
                                         {"baseline_m", &o.baseline_m, 1e-3, 10},
                                         {"disparity_step_px", &o.disparity_step_px, 0, 10},
                                         {"max_incidence_deg", &incidence_deg, 0, 90},
                                         {"edge_jump_ratio", &o.edge_jump_ratio, 0, 10},
                                         {"dropout", &o.dropout, 0, 1}});
      !s.ok()) {
    return s;
  }
  if (o.min_range_m >= o.max_range_m) return node.Error("min_range_m", "must be below max_range_m");
  o.max_incidence_rad = incidence_deg * M_PI / 180;
  o.rate_hz = spec->rate_hz;
  // The frustum through the outer pixel edges.
  spec->view = {.axes = geometry::FieldOfView::Axes::kOptical,
                .horizontal_min_rad = std::atan((-0.5 - o.cx) / o.fx),
                .horizontal_max_rad = std::atan((o.width - 0.5 - o.cx) / o.fx),
                .vertical_min_rad = std::atan((-0.5 - o.cy) / o.fy),
                .vertical_max_rad = std::atan((o.height - 0.5 - o.cy) / o.fy),
                .min_range_m = o.min_range_m,
                .max_range_m = o.max_range_m};
  if (!spec->view.Valid()) return node.Error("cx", "the principal point is outside the image");
  absl::StatusOr<SimWorld*> world = context.World();
  if (!world.ok()) return world.status();
  return std::make_unique<SimFrameSensor>(
      *std::move(spec),
      [o](const ShapeSet& w, const Eigen::Isometry3d& X_WC, uint64_t seed) {
        return SimulateDepthFrame(w, X_WC, o, seed);
      },
      *world, context);
}

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeSimLidar3d(const config::ConfigNode& node,
                                                            RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id", "driver", "frame_id", "kind", "rate_hz", "beams",
                                       "min_elevation_deg", "max_elevation_deg", "azimuth_step_deg",
                                       "min_range_m", "max_range_m", "noise_sigma_m", "dropout"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<FrameSensorSpec> spec = ReadSpec(node, context, "lidar3d", 10);
  if (!spec.ok()) return spec.status();
  SpinningLidarOptions o;
  absl::StatusOr<int> beams = node.Int("beams", o.beams);
  if (!beams.ok()) return beams.status();
  if (*beams < 1 || *beams > 256) return node.Error("beams", "must be in 1..256");
  o.beams = *beams;
  double min_el = o.min_elevation_rad * 180 / M_PI, max_el = o.max_elevation_rad * 180 / M_PI;
  double step = o.azimuth_step_rad * 180 / M_PI;
  if (absl::Status s = node.ReadInRange({{"min_elevation_deg", &min_el, -90, 90},
                                         {"max_elevation_deg", &max_el, -90, 90},
                                         {"azimuth_step_deg", &step, 0.01, 10},
                                         {"min_range_m", &o.min_range_m, 0, 1000},
                                         {"max_range_m", &o.max_range_m, 0.01, 1000},
                                         {"noise_sigma_m", &o.noise_sigma_m, 0, 10},
                                         {"dropout", &o.dropout, 0, 1}});
      !s.ok()) {
    return s;
  }
  if (min_el >= max_el) return node.Error("min_elevation_deg", "must be below max_elevation_deg");
  if (o.min_range_m >= o.max_range_m) return node.Error("min_range_m", "must be below max_range_m");
  o.min_elevation_rad = min_el * M_PI / 180;
  o.max_elevation_rad = max_el * M_PI / 180;
  o.azimuth_step_rad = step * M_PI / 180;
  o.rate_hz = spec->rate_hz;
  spec->view = {.axes = geometry::FieldOfView::Axes::kForwardX,
                .horizontal_min_rad = -M_PI,
                .horizontal_max_rad = M_PI,
                .vertical_min_rad = o.min_elevation_rad,
                .vertical_max_rad = o.max_elevation_rad,
                .min_range_m = o.min_range_m,
                .max_range_m = o.max_range_m};
  absl::StatusOr<SimWorld*> world = context.World();
  if (!world.ok()) return world.status();
  return std::make_unique<SimFrameSensor>(
      *std::move(spec),
      [o](const ShapeSet& w, const Eigen::Isometry3d& X_WS, uint64_t seed) {
        return SimulateLidarRevolution(w, X_WS, o, seed);
      },
      *world, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(RangeSensor, "sim_rgbd", MakeSimRgbd);
DESIGNATE_REGISTER_DRIVER(RangeSensor, "sim_lidar3d", MakeSimLidar3d);

}  // namespace designate::hardware
