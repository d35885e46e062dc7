// The simulated tilting lidar (driver "sim"): a 2D lidar on the rig's pan-tilt unit. A sweep
// aims the PTU at the window's start at full speed, then tilts through the window at the scan
// speed, taking one line per lidar period with the sensor pose and joints of that moment. The
// robot's own links are in the world, so the arm shows up in the returns.
#include <atomic>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/sensor_config.h"
#include "hardware_gateway/sim/lidar_model.h"
#include "hardware_gateway/sim/sim_world.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

class SimTiltingLidar final : public RangeSensor {
 public:
  SimTiltingLidar(std::string id, std::string frame_id, int sensor_link, LidarOptions options,
                  double scan_speed, SweepWindow default_window, uint64_t seed, SimWorld* world,
                  PanTilt* pan_tilt, RigContext& context)
      : id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        sensor_link_(sensor_link),
        options_(options),
        scan_speed_(scan_speed),
        default_window_(default_window),
        seed_(seed),
        world_(world),
        pan_tilt_(pan_tilt),
        gate_(context.gate) {
    // One line's fan; its thickness is the beam divergence (UTM-30LX: about 0.25 deg).
    view_ = {.axes = geometry::FieldOfView::Axes::kForwardX,
             .horizontal_min_rad = -options.fov_rad / 2,
             .horizontal_max_rad = options.fov_rad / 2,
             .vertical_min_rad = -0.125 * M_PI / 180,
             .vertical_max_rad = 0.125 * M_PI / 180,
             .min_range_m = options.min_range_m,
             .max_range_m = options.max_range_m};
  }

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  geometry::SensorKind kind() const override { return geometry::SensorKind::kSwept2d; }
  const geometry::FieldOfView& view() const override { return view_; }
  SweepWindow DefaultWindow() const override { return default_window_; }

  absl::StatusOr<double> Sweep(const SweepWindow& window,
                               const std::function<bool(ScanLine)>& on_line) override {
    std::unique_lock busy(sweeping_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("a scan of '", id_, "' is already running"));
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    absl::StatusOr<double> approach = pan_tilt_->MoveTo(window.pan, window.tilt_min);
    if (!approach.ok()) return approach.status();
    bool cancelled = false;
    const PanTiltTick tick = [&](const PanTiltState&, int64_t stamp_ns) {
      const JointSnapshot joints = world_->joints().Get();
      ScanLine line;
      line.stamp_ns = stamp_ns;
      line.X_WS = world_->model().CalcLinkPose(sensor_link_, joints.positions);
      line.p_SP_S = SimulateLine(world_->At(joints.positions), line.X_WS, options_,
                                 seed_ * 0x9E3779B97F4A7C15ULL + line_counter_++);
      line.joints = joints;
      cancelled = !on_line(std::move(line));
      return !cancelled;
    };
    absl::StatusOr<double> sweep =
        pan_tilt_->MoveTo(window.pan, window.tilt_max, scan_speed_, 1.0 / options_.rate_hz, tick);
    if (!sweep.ok()) return sweep.status();
    return *approach + *sweep;
  }

 private:
  std::string id_, frame_id_;
  int sensor_link_;
  LidarOptions options_;
  geometry::FieldOfView view_;
  double scan_speed_;
  SweepWindow default_window_;
  uint64_t seed_;
  SimWorld* world_;
  PanTilt* pan_tilt_;
  MotionGate* gate_;
  std::mutex sweeping_;  // guards no data: one scan at a time (try_lock refuses a second).
  std::atomic<uint64_t> line_counter_{0};
};

absl::Status ReadOptions(const config::ConfigNode& node, LidarOptions* o) {
  absl::StatusOr<int> beams = node.Int("beams", o->beams);
  if (!beams.ok()) return beams.status();
  if (*beams < 1 || *beams > 100000) return node.Error("beams", "must be in 1..100000");
  o->beams = *beams;
  double fov_deg = o->fov_rad * 180 / M_PI;
  if (absl::Status s = node.ReadInRange({{"fov_deg", &fov_deg, 1, 360},
                                         {"min_range_m", &o->min_range_m, 0, 1000},
                                         {"max_range_m", &o->max_range_m, 0.01, 1000},
                                         {"rate_hz", &o->rate_hz, 0.1, 1000},
                                         {"noise_sigma_m", &o->noise_sigma_m, 0, 10},
                                         {"dropout", &o->dropout, 0, 1},
                                         {"outliers", &o->outliers, 0, 1},
                                         {"mixed_pixels", &o->mixed_pixels, 0, 1},
                                         {"edge_jump_m", &o->edge_jump_m, 0, 100}});
      !s.ok()) {
    return s;
  }
  o->fov_rad = fov_deg * M_PI / 180;
  if (o->min_range_m >= o->max_range_m)
    return node.Error("min_range_m", "must be below max_range_m");
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeSimTiltingLidar(const config::ConfigNode& node,
                                                                 RigContext& context) {
  if (absl::Status s = node.CheckKeys(
          {"id", "driver", "frame_id", "scan_speed", "default_tilt_center", "default_tilt_range",
           "default_pan", "kind", "beams", "fov_deg", "min_range_m", "max_range_m", "rate_hz",
           "noise_sigma_m", "dropout", "outliers", "mixed_pixels", "edge_jump_m"});
      !s.ok()) {
    return s;
  }
  if (context.pan_tilt == nullptr) {
    return node.Error("", "the simulated lidar tilts on a pan-tilt unit: configure pan_tilt too");
  }
  absl::StatusOr<double> speed = node.Positive("scan_speed", 0.35);
  absl::StatusOr<double> center = node.Double("default_tilt_center", 0.3);
  absl::StatusOr<double> range = node.Positive("default_tilt_range", 0.6);
  absl::StatusOr<double> pan = node.Double("default_pan", 0.0);
  for (const auto* v : {&speed, &center, &range, &pan}) {
    if (!v->ok()) return v->status();
  }
  absl::StatusOr<SensorMount> mount = ReadSensorMount(node, "lidar", geometry::SensorKind::kSwept2d,
                                                      {geometry::SensorKind::kSwept2d}, context);
  if (!mount.ok()) return mount.status();
  LidarOptions options;
  if (absl::Status s = ReadOptions(node, &options); !s.ok()) return s;
  absl::StatusOr<SimWorld*> world = context.World();
  if (!world.ok()) return world.status();
  const SweepWindow window{*pan, *center - *range / 2, *center + *range / 2};
  return std::make_unique<SimTiltingLidar>(mount->id, mount->frame_id, mount->link, options, *speed,
                                           window, context.seed, *world, context.pan_tilt, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(RangeSensor, "sim", MakeSimTiltingLidar);

}  // namespace designate::hardware
