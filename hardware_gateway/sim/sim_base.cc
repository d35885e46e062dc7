// The simulated mobile base (driver "sim"): a cart that drives on the ground exactly as
// commanded, one step per control period of device time, writing its planar joints (x, y, yaw)
// to the joint store so everything mounted on it moves with it. Its odometry is the truth; the
// covariance it reports grows as a wheel odometry's would (odometry_noise per metre and per radian
// driven), so a client sees what a real base would tell it.
#include <atomic>
#include <cmath>
#include <mutex>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "libs/common/mutex.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

struct SimBaseOptions {
  std::string id = "base";
  std::vector<Eigen::Vector2d> footprint;
  BaseLimits limits;
  double control_period_s = 0.02;
  double watchdog_s = 0.5;
  double max_drive_m = 20.0;
  double sigma_per_m = 0.02;    // m of position error per m driven.
  double sigma_per_rad = 0.02;  // rad of heading error per rad turned.
};

class SimBase final : public MobileBase {
 public:
  SimBase(SimBaseOptions options, std::vector<int> indices, RigContext& context)
      : options_(std::move(options)),
        indices_(std::move(indices)),
        odom_frame_(context.description->base.odom_frame),
        base_link_(context.description->base.base_link),
        joint_names_(context.description->base.joint_names),
        clock_(context.clock),
        store_(context.joints),
        gate_(context.gate) {}

  const std::string& id() const override { return options_.id; }
  const std::string& odom_frame() const override { return odom_frame_; }
  const std::string& base_link() const override { return base_link_; }
  const std::vector<std::string>& joint_names() const override { return joint_names_; }
  const std::vector<Eigen::Vector2d>& footprint() const override { return options_.footprint; }
  const BaseLimits& limits() const override { return options_.limits; }
  double control_period_s() const override { return options_.control_period_s; }
  double watchdog_s() const override { return options_.watchdog_s; }
  double max_drive_m() const override { return options_.max_drive_m; }

  BaseState State() const override {
    const JointSnapshot joints = store_->Get();
    BaseState state;
    state.stamp_ns = joints.stamp_ns;
    state.pose = {joints.positions[indices_[0]], joints.positions[indices_[1]],
                  joints.positions[indices_[2]]};
    MutexLock lock(&state_mutex_);
    state.forward_mps = forward_mps_;
    state.yaw_rate_rps = yaw_rate_rps_;
    state.covariance = covariance_;
    state.moving = moving_;
    return state;
  }

  absl::StatusOr<double> DriveTo(const Pose2d& goal, const BaseTick& tick) override {
    if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.yaw)) {
      return absl::InvalidArgumentError(
          absl::StrCat("base goal (", goal.x, ", ", goal.y, ", ", goal.yaw, ") must be finite"));
    }
    const Pose2d start = State().pose;
    const double distance = std::hypot(goal.x - start.x, goal.y - start.y);
    if (distance > options_.max_drive_m) {
      return absl::InvalidArgumentError(absl::StrCat("base goal (", goal.x, ", ", goal.y, ") is ",
                                                     distance, " m away, over the limit of ",
                                                     options_.max_drive_m, " m for one drive"));
    }
    const geometry::PlanarDrive drive(start, goal, options_.limits);
    return Run(
        drive.duration_s(), [&](double t) { return drive.At(t); }, tick);
  }

  absl::StatusOr<double> DriveVelocity(double forward_mps, double yaw_rate_rps, double duration_s,
                                       const BaseTick& tick) override {
    const BaseLimits& l = options_.limits;
    if (!std::isfinite(forward_mps) || std::abs(forward_mps) > l.max_speed_mps) {
      return absl::InvalidArgumentError(absl::StrCat(
          "forward_mps ", forward_mps, " is beyond the base's limit of ", l.max_speed_mps, " m/s"));
    }
    if (!std::isfinite(yaw_rate_rps) || std::abs(yaw_rate_rps) > l.max_yaw_rate_rps) {
      return absl::InvalidArgumentError(absl::StrCat("yaw_rate_rps ", yaw_rate_rps,
                                                     " is beyond the base's limit of ",
                                                     l.max_yaw_rate_rps, " rad/s"));
    }
    if (!std::isfinite(duration_s) || duration_s < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("duration_s must be >= 0 (0: the watchdog), got ", duration_s));
    }
    const double hold =
        duration_s == 0 ? options_.watchdog_s : std::min(duration_s, options_.watchdog_s);
    // Ramp to the command, hold it, ramp down: each rate within its acceleration limit.
    const double ramp = std::max(std::abs(forward_mps) / l.max_acceleration_mps2,
                                 std::abs(yaw_rate_rps) / l.max_yaw_acceleration_rps2);
    const double total = hold + ramp;
    const Pose2d start = State().pose;
    Pose2d pose = start;
    double last_t = 0;
    const auto profile = [&](double t) {
      const double up = ramp > 0 ? std::min(1.0, t / ramp) : 1.0;
      const double down = ramp > 0 ? std::clamp((total - t) / ramp, 0.0, 1.0) : 1.0;
      const double scale = std::min(up, down);
      const double v = forward_mps * scale, w = yaw_rate_rps * scale;
      const double dt = t - last_t;
      last_t = t;
      pose.x += v * dt * std::cos(pose.yaw + 0.5 * w * dt);
      pose.y += v * dt * std::sin(pose.yaw + 0.5 * w * dt);
      pose.yaw = std::remainder(pose.yaw + w * dt, 2 * M_PI);
      return geometry::DriveSample{pose, v, w};
    };
    return Run(total, profile, tick);
  }

 private:
  // Steps `sample` (device time from the start -> where the base is) to `duration` s.
  absl::StatusOr<double> Run(double duration,
                             const std::function<geometry::DriveSample(double)>& sample,
                             const BaseTick& tick) {
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    std::unique_lock busy(motion_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("base '", options_.id, "' is already driving"));
    SetMoving(true, 0, 0);
    absl::Status result = absl::OkStatus();
    double t = 0;
    geometry::Pose2d previous = State().pose;
    while (t < duration) {
      if (gate_->stopped()) {
        result = absl::AbortedError(absl::StrCat("base '", options_.id, "' stopped by Stop"));
        break;
      }
      const double step = std::min(options_.control_period_s, duration - t);
      clock_->Advance(step);
      t += step;
      const geometry::DriveSample now = sample(t);
      Write(now, previous);
      previous = now.pose;
      if (tick && !tick(duration > 0 ? t / duration : 1.0, State())) {
        result = absl::CancelledError(
            absl::StrCat("base '", options_.id, "' stopped: the client went away"));
        break;
      }
    }
    SetMoving(false, 0, 0);
    store_->Set(indices_, Eigen::Vector3d(previous.x, previous.y, previous.yaw),
                Eigen::Vector3d::Zero());
    if (!result.ok()) return result;
    return t;
  }

  void Write(const geometry::DriveSample& now, const geometry::Pose2d& previous) {
    const double c = std::cos(now.pose.yaw), s = std::sin(now.pose.yaw);
    store_->Set(indices_, Eigen::Vector3d(now.pose.x, now.pose.y, now.pose.yaw),
                Eigen::Vector3d(now.forward_mps * c, now.forward_mps * s, now.yaw_rate_rps));
    const double ds = std::hypot(now.pose.x - previous.x, now.pose.y - previous.y);
    const double dyaw = std::abs(std::remainder(now.pose.yaw - previous.yaw, 2 * M_PI));
    MutexLock lock(&state_mutex_);
    forward_mps_ = now.forward_mps;
    yaw_rate_rps_ = now.yaw_rate_rps;
    const double var_xy = std::pow(options_.sigma_per_m * ds, 2);
    covariance_(0, 0) += var_xy;
    covariance_(1, 1) += var_xy;
    covariance_(2, 2) += std::pow(options_.sigma_per_rad * dyaw, 2);
  }

  void SetMoving(bool moving, double v, double w) {
    MutexLock lock(&state_mutex_);
    moving_ = moving;
    forward_mps_ = v;
    yaw_rate_rps_ = w;
  }

  SimBaseOptions options_;
  std::vector<int> indices_;  // x, y, yaw in the joint store.
  std::string odom_frame_, base_link_;
  std::vector<std::string> joint_names_;
  DeviceClock* clock_;
  JointStateStore* store_;
  MotionGate* gate_;
  std::mutex motion_;  // guards no data: one drive at a time (try_lock refuses a second).
  mutable Mutex state_mutex_;
  double forward_mps_ ABSL_GUARDED_BY(state_mutex_) = 0;
  double yaw_rate_rps_ ABSL_GUARDED_BY(state_mutex_) = 0;
  Eigen::Matrix3d covariance_ ABSL_GUARDED_BY(state_mutex_) = Eigen::Matrix3d::Zero();
  bool moving_ ABSL_GUARDED_BY(state_mutex_) = false;
};

absl::StatusOr<std::vector<Eigen::Vector2d>> ReadFootprint(const config::ConfigNode& node) {
  std::vector<Eigen::Vector2d> footprint;
  const YAML::Node list = node.node()["footprint"];
  if (!list) return node.Error("footprint", "is required: the base's outline in base_link, m");
  if (!list.IsSequence() || list.size() < 3)
    return node.Error("footprint", "must list at least 3 [x, y] corners");
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsSequence() || list[i].size() != 2)
      return node.Error("footprint", absl::StrCat("corner ", i, " must be [x, y]"));
    const Eigen::Vector2d corner(list[i][0].as<double>(), list[i][1].as<double>());
    if (!corner.allFinite() || corner.cwiseAbs().maxCoeff() > 100) {
      return node.Error("footprint", absl::StrCat("corner ", i, " must be finite, within 100 m"));
    }
    footprint.push_back(corner);
  }
  return footprint;
}

absl::StatusOr<std::unique_ptr<MobileBase>> MakeSimBase(const config::ConfigNode& node,
                                                        RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id", "driver", "odom_frame", "footprint", "max_speed",
                                       "max_yaw_rate", "max_acceleration", "max_yaw_acceleration",
                                       "control_period_s", "watchdog_s", "max_drive_m",
                                       "odometry_noise_per_m", "odometry_noise_per_rad"});
      !s.ok()) {
    return s;
  }
  SimBaseOptions options;
  absl::StatusOr<std::string> id = node.String("id", "base");
  if (!id.ok()) return id.status();
  options.id = *id;
  absl::StatusOr<std::vector<Eigen::Vector2d>> footprint = ReadFootprint(node);
  if (!footprint.ok()) return footprint.status();
  options.footprint = *std::move(footprint);
  BaseLimits& l = options.limits;
  if (absl::Status s = node.ReadInRange({
          {"max_speed", &l.max_speed_mps, 1e-3, 10},
          {"max_yaw_rate", &l.max_yaw_rate_rps, 1e-3, 10},
          {"max_acceleration", &l.max_acceleration_mps2, 1e-3, 100},
          {"max_yaw_acceleration", &l.max_yaw_acceleration_rps2, 1e-3, 100},
          {"control_period_s", &options.control_period_s, 1e-3, 1},
          {"watchdog_s", &options.watchdog_s, 0.01, 10},
          {"max_drive_m", &options.max_drive_m, 0.01, 1000},
          {"odometry_noise_per_m", &options.sigma_per_m, 0, 1},
          {"odometry_noise_per_rad", &options.sigma_per_rad, 0, 1},
      });
      !s.ok()) {
    return s;
  }
  std::vector<int> indices;
  for (const std::string& name : context.description->base.joint_names) {
    absl::StatusOr<int> index = context.joints->Index(name);
    if (!index.ok()) return index.status();
    indices.push_back(*index);
  }
  if (indices.size() != 3) return node.Error("", "the base needs its x, y and yaw joints");
  return std::make_unique<SimBase>(std::move(options), std::move(indices), context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(MobileBase, "sim", MakeSimBase);

}  // namespace designate::hardware
