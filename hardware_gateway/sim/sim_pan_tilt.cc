// The simulated pan-tilt unit (driver "sim"): two URDF joints moved with trapezoidal profiles
// at the joints' velocity limits and a configured acceleration, in device time.
#include <mutex>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/pan_tilt_axis.h"
#include "hardware_gateway/sim/motion_profile.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

using Axis = PanTiltAxis;

class SimPanTilt final : public PanTilt {
 public:
  SimPanTilt(std::string id, Axis pan, Axis tilt, double a_max, double period, RigContext& context)
      : id_(std::move(id)),
        pan_(std::move(pan)),
        tilt_(std::move(tilt)),
        a_max_(a_max),
        period_(period),
        clock_(context.clock),
        joints_(context.joints),
        gate_(context.gate) {}

  const std::string& id() const override { return id_; }
  const std::string& pan_joint() const override { return pan_.joint; }
  const std::string& tilt_joint() const override { return tilt_.joint; }
  robot_model::JointLimits pan_limits() const override { return pan_.limits; }
  robot_model::JointLimits tilt_limits() const override { return tilt_.limits; }

  PanTiltState State() const override {
    const JointSnapshot s = joints_->Get();
    return {s.positions[pan_.index], s.positions[tilt_.index],
            s.velocities[pan_.index] != 0 || s.velocities[tilt_.index] != 0};
  }

  absl::StatusOr<double> MoveTo(double pan, double tilt, double max_tilt_velocity,
                                double tick_period_s, const PanTiltTick& tick) override {
    if (absl::Status s = pan_.CheckTarget("pan", pan); !s.ok()) return s;
    if (absl::Status s = tilt_.CheckTarget("tilt", tilt); !s.ok()) return s;
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    std::unique_lock busy(motion_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("pan-tilt unit '", id_, "' is already moving"));
    const PanTiltState start = State();
    const double tilt_speed = max_tilt_velocity > 0
                                  ? std::min(max_tilt_velocity, tilt_.limits.velocity)
                                  : tilt_.limits.velocity;
    const TrapezoidProfile pan_profile(start.pan, pan, pan_.limits.velocity, a_max_);
    const TrapezoidProfile tilt_profile(start.tilt, tilt, tilt_speed, a_max_);
    const double duration = std::max(pan_profile.duration(), tilt_profile.duration());
    const double period = tick_period_s > 0 ? tick_period_s : period_;
    for (double t = 0; t < duration;) {
      if (gate_->stopped()) {
        Hold();
        return absl::AbortedError(absl::StrCat("pan-tilt unit '", id_, "' stopped by Stop"));
      }
      clock_->Advance(std::min(period, duration - t));
      t = std::min(t + period, duration);
      joints_->Set({pan_.index, tilt_.index},
                   Eigen::Vector2d(pan_profile.Position(t), tilt_profile.Position(t)),
                   Eigen::Vector2d(pan_profile.Velocity(t), tilt_profile.Velocity(t)));
      if (tick && !tick(State(), clock_->NowNs())) {
        Hold();
        return absl::CancelledError(absl::StrCat("pan-tilt motion of '", id_, "' cancelled"));
      }
    }
    Hold();
    return duration;
  }

 private:
  void Hold() {
    const PanTiltState s = State();
    joints_->Set({pan_.index, tilt_.index}, Eigen::Vector2d(s.pan, s.tilt),
                 Eigen::Vector2d::Zero());
  }

  std::string id_;
  Axis pan_, tilt_;
  double a_max_, period_;
  DeviceClock* clock_;
  JointStateStore* joints_;
  MotionGate* gate_;
  std::mutex motion_;  // guards no data: one motion at a time (try_lock refuses a second).
};

absl::StatusOr<std::unique_ptr<PanTilt>> MakeSimPanTilt(const config::ConfigNode& node,
                                                        RigContext& context) {
  if (absl::Status s = node.CheckKeys(
          {"id", "driver", "pan_joint", "tilt_joint", "max_acceleration", "control_period_s"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> id = node.String("id", "ptu");
  absl::StatusOr<double> a_max = node.Positive("max_acceleration", 4.0);
  absl::StatusOr<double> period = node.Positive("control_period_s", 0.01);
  if (!id.ok()) return id.status();
  if (!a_max.ok()) return a_max.status();
  if (!period.ok()) return period.status();
  absl::StatusOr<Axis> pan = ReadPanTiltAxis(node, "pan_joint", context);
  if (!pan.ok()) return pan.status();
  absl::StatusOr<Axis> tilt = ReadPanTiltAxis(node, "tilt_joint", context);
  if (!tilt.ok()) return tilt.status();
  return std::make_unique<SimPanTilt>(*id, *pan, *tilt, *a_max, *period, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(PanTilt, "sim", MakeSimPanTilt);

}  // namespace designate::hardware
