// The simulated arm (driver "sim"): follows a joint trajectory exactly, interpolating linearly
// between its points, one step per control period of device time. The arm starts at the rig's
// initial joint state; the segment from there to the first point is checked like the others.
#include <mutex>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "hardware_gateway/driver_registry.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

constexpr double kStartTolerance = 1e-3;  // rad or m: a point at t = 0 must be where the arm is.
constexpr double kSpeedTolerance = 1e-3;  // relative slack on velocity limits (rounding).

struct ArmJoint {
  std::string name;
  int index = -1;  // in the joint store.
  robot_model::JointLimits limits;
};

class SimArm final : public Manipulator {
 public:
  SimArm(std::string id, std::vector<ArmJoint> joints, double period, RigContext& context)
      : id_(std::move(id)),
        joints_(std::move(joints)),
        period_(period),
        clock_(context.clock),
        store_(context.joints),
        gate_(context.gate) {
    for (const ArmJoint& j : joints_) names_.push_back(j.name);
  }

  const std::string& id() const override { return id_; }
  const std::vector<std::string>& joint_names() const override { return names_; }
  double control_period_s() const override { return period_; }
  bool moving() const override { return moving_; }

  absl::Status Validate(const ArmTrajectory& trajectory) const override {
    std::vector<int> map;
    if (absl::Status s = MapJoints(trajectory, &map); !s.ok()) return s;
    if (absl::Status s = CheckPoints(trajectory, map); !s.ok()) return s;
    const Plan plan = MakePlan(trajectory, map);
    return CheckSpeeds(plan);
  }

  absl::Status Execute(const ArmTrajectory& trajectory,
                       const std::function<bool(const ArmProgress&)>& on_progress) override {
    if (absl::Status s = Validate(trajectory); !s.ok()) return s;
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    std::unique_lock busy(motion_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("arm '", id_, "' is already executing a trajectory"));
    std::vector<int> map;
    (void)MapJoints(trajectory, &map);
    const Plan plan = MakePlan(trajectory, map);
    moving_ = true;
    const double duration = plan.times.back();
    absl::Status result = absl::OkStatus();
    for (double t = 0; t < duration;) {
      if (gate_->stopped()) {
        result = absl::AbortedError(absl::StrCat("arm '", id_, "' stopped by Stop"));
        break;
      }
      clock_->Advance(std::min(period_, duration - t));
      t = std::min(t + period_, duration);
      Apply(plan, t);
      if (!on_progress({t / duration, store_->Get()})) {
        result =
            absl::CancelledError(absl::StrCat("arm '", id_, "' stopped: the client went away"));
        break;
      }
    }
    Hold();
    moving_ = false;
    return result;
  }

 private:
  // The trajectory over all arm joints, with the current state prepended at t = 0.
  struct Plan {
    std::vector<double> times;
    std::vector<Eigen::VectorXd> positions;  // one entry per arm joint.
    Eigen::VectorXd start;                   // where the arm is now.
  };

  absl::Status MapJoints(const ArmTrajectory& trajectory, std::vector<int>* map) const {
    if (trajectory.joint_names.empty())
      return absl::InvalidArgumentError("the trajectory names no joints");
    if (trajectory.times_s.empty())
      return absl::InvalidArgumentError("the trajectory has no points");
    for (const std::string& name : trajectory.joint_names) {
      const auto it = std::find(names_.begin(), names_.end(), name);
      if (it == names_.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat("joint '", name, "' is not a joint of arm '", id_,
                         "' (joints: ", absl::StrJoin(names_, ", "), ")"));
      }
      const int index = static_cast<int>(it - names_.begin());
      if (std::find(map->begin(), map->end(), index) != map->end()) {
        return absl::InvalidArgumentError(absl::StrCat("joint '", name, "' is named twice"));
      }
      map->push_back(index);
    }
    return absl::OkStatus();
  }

  absl::Status CheckPoints(const ArmTrajectory& trajectory, const std::vector<int>& map) const {
    if (trajectory.positions.size() != trajectory.times_s.size()) {
      return absl::InvalidArgumentError("the trajectory needs one position vector per time");
    }
    double previous = -1.0;
    for (size_t p = 0; p < trajectory.times_s.size(); ++p) {
      const double t = trajectory.times_s[p];
      if (!std::isfinite(t) || t < 0 || t <= previous) {
        return absl::InvalidArgumentError(
            absl::StrCat("point ", p, ": time_from_start ", t,
                         " s must be >= 0 and after the previous point's"));
      }
      previous = t;
      if (trajectory.positions[p].size() != static_cast<int>(map.size())) {
        return absl::InvalidArgumentError(absl::StrCat("point ", p, " has ",
                                                       trajectory.positions[p].size(),
                                                       " positions for ", map.size(), " joints"));
      }
      for (size_t k = 0; k < map.size(); ++k) {
        const ArmJoint& joint = joints_[map[k]];
        const double q = trajectory.positions[p][k];
        if (!std::isfinite(q)) {
          return absl::InvalidArgumentError(absl::StrCat("point ", p, ": joint '", joint.name,
                                                         "' position ", q, " is not finite"));
        }
        if (q < joint.limits.lower - 1e-9 || q > joint.limits.upper + 1e-9) {
          return absl::InvalidArgumentError(absl::StrCat(
              "point ", p, ": joint '", joint.name, "' position ", q, " is outside its limits [",
              joint.limits.lower, ", ", joint.limits.upper, "]"));
        }
      }
    }
    return absl::OkStatus();
  }

  Plan MakePlan(const ArmTrajectory& trajectory, const std::vector<int>& map) const {
    const JointSnapshot now = store_->Get();
    Eigen::VectorXd current(joints_.size());
    for (size_t j = 0; j < joints_.size(); ++j) current[j] = now.positions[joints_[j].index];
    Plan plan;
    plan.times.push_back(0.0);
    plan.positions.push_back(current);
    for (size_t p = 0; p < trajectory.times_s.size(); ++p) {
      Eigen::VectorXd q = plan.positions.back();
      for (size_t k = 0; k < map.size(); ++k) q[map[k]] = trajectory.positions[p][k];
      if (trajectory.times_s[p] == 0.0) {
        plan.positions.front() = q;  // checked against `current` in CheckSpeeds.
        continue;
      }
      plan.times.push_back(trajectory.times_s[p]);
      plan.positions.push_back(q);
    }
    plan.start = current;
    return plan;
  }

  absl::Status CheckSpeeds(const Plan& plan) const {
    for (size_t j = 0; j < joints_.size(); ++j) {
      const double jump = std::abs(plan.positions.front()[j] - plan.start[j]);
      if (jump > kStartTolerance) {
        return absl::InvalidArgumentError(absl::StrCat(
            "point 0 (t = 0): joint '", joints_[j].name, "' at ", plan.positions.front()[j], " is ",
            jump, " away from where the arm is (", plan.start[j], ")"));
      }
    }
    for (size_t s = 1; s < plan.times.size(); ++s) {
      const double dt = plan.times[s] - plan.times[s - 1];
      for (size_t j = 0; j < joints_.size(); ++j) {
        const double speed = std::abs(plan.positions[s][j] - plan.positions[s - 1][j]) / dt;
        const double limit = joints_[j].limits.velocity;
        if (speed > limit * (1 + kSpeedTolerance) + 1e-9) {
          return absl::InvalidArgumentError(
              absl::StrCat("segment ending at point ", s - 1, ": joint '", joints_[j].name,
                           "' moves at ", speed, " (rad or m)/s, over its velocity limit ", limit));
        }
      }
    }
    return absl::OkStatus();
  }

  void Apply(const Plan& plan, double t) {
    size_t s = 1;
    while (s + 1 < plan.times.size() && plan.times[s] < t) ++s;
    const double t0 = plan.times[s - 1], t1 = plan.times[s];
    const double a = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    const Eigen::VectorXd q =
        plan.positions[s - 1] + a * (plan.positions[s] - plan.positions[s - 1]);
    const Eigen::VectorXd v =
        t >= plan.times.back()
            ? Eigen::VectorXd::Zero(q.size())
            : Eigen::VectorXd((plan.positions[s] - plan.positions[s - 1]) / (t1 - t0));
    Write(q, v);
  }

  void Hold() {
    const JointSnapshot now = store_->Get();
    Eigen::VectorXd q(joints_.size());
    for (size_t j = 0; j < joints_.size(); ++j) q[j] = now.positions[joints_[j].index];
    Write(q, Eigen::VectorXd::Zero(q.size()));
  }

  void Write(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    std::vector<int> indices;
    for (const ArmJoint& j : joints_) indices.push_back(j.index);
    store_->Set(indices, q, v);
  }

  std::string id_;
  std::vector<ArmJoint> joints_;
  std::vector<std::string> names_;
  double period_;
  DeviceClock* clock_;
  JointStateStore* store_;
  MotionGate* gate_;
  std::mutex motion_;  // guards no data: one motion at a time (try_lock refuses a second).
  std::atomic<bool> moving_{false};
};

absl::StatusOr<std::unique_ptr<Manipulator>> MakeSimArm(const config::ConfigNode& node,
                                                        RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id", "driver", "control_period_s"}); !s.ok()) return s;
  absl::StatusOr<std::string> id = node.String("id", "arm");
  absl::StatusOr<double> period = node.Positive("control_period_s", 0.01);
  if (!id.ok()) return id.status();
  if (!period.ok()) return period.status();
  std::vector<ArmJoint> joints;
  for (const std::string& name : context.description->arm_joint_names) {
    const int model_index = *context.model->FindJoint(name);
    const robot_model::Joint& joint = context.model->joint(model_index);
    absl::StatusOr<int> index = context.joints->Index(name);
    if (!index.ok()) return index.status();
    robot_model::JointLimits limits = joint.limits;
    if (!std::isfinite(limits.velocity)) {
      return node.Error("",
                        absl::StrCat("arm joint '", name, "' needs a velocity limit in the URDF"));
    }
    joints.push_back({name, *index, limits});
  }
  return std::make_unique<SimArm>(*id, std::move(joints), *period, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(Manipulator, "sim", MakeSimArm);

}  // namespace designate::hardware
