#pragma once

// A rig: the robot description plus its devices, built from the gateway's YAML section
// (docs/hardware_gateway.md). Each device names its driver; drivers register themselves by name
// (driver_registry.h), so adding one touches no code here.

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "hardware_gateway/device_clock.h"
#include "hardware_gateway/devices.h"
#include "hardware_gateway/joint_state_store.h"
#include "libs/robot_model/robot_model.h"

namespace designate::hardware {

class SimWorld;

/// What the end effector publishes (SPEC "Goal pose"): pitch method 1 or 2 with its value, and
/// the tool point's pose X_TE in the tip link T.
struct EndEffector {
  int pitch_method = 2;
  double pitch_value = 0.0;  // method 1: rad; method 2: m.
  std::string tip_link;
  Eigen::Isometry3d X_TE = Eigen::Isometry3d::Identity();
};

/// A frame fixed to a link (robot.static_transforms), added to the URDF as a fixed link.
struct StaticTransform {
  std::string parent, child;
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();  // as given.
};

/// The mobile base as the URDF holds it: planar joints (x, y, yaw) from the odometry frame to
/// the robot's own root link, added by the rig when the config has a `base` section.
struct BaseDescription {
  std::string odom_frame;  // empty: no base.
  std::string base_link;
  std::vector<std::string> joint_names;  // x, y, yaw.
};

struct RigDescription {
  std::string urdf;
  std::string arm_base_link, arm_tip_link;
  std::vector<std::string> arm_joint_names;  // base to tip.
  std::vector<std::string> ptu_joint_names;  // pan, tilt; empty without a PTU.
  EndEffector end_effector;
  std::vector<StaticTransform> static_transforms;
  Eigen::Vector3d p_WGround_W = Eigen::Vector3d::Zero();  // a point on the ground, W.
  Eigen::Vector3d n_Ground_W = Eigen::Vector3d::UnitZ();  // its unit normal, W.
  BaseDescription base;
};

struct DeviceEntry {
  std::string id;
  std::string kind;  // "camera", "range_sensor", "pan_tilt", "arm".
  std::string driver;
  std::string frame_id;
};

/// What a driver factory gets besides its own config node.
struct RigContext {
  const robot_model::RobotModel* model = nullptr;
  const RigDescription* description = nullptr;
  DeviceClock* clock = nullptr;
  JointStateStore* joints = nullptr;
  MotionGate* gate = nullptr;
  PanTilt* pan_tilt = nullptr;  // built before the range sensor; nullptr without one.
  std::string base_dir;         // relative file paths are resolved against it.
  uint64_t seed = 1;
  std::string scene;  // the simulated scene (file or built-in name).

  /// The simulated world (scene plus the robot's own links), created on first use.
  absl::StatusOr<SimWorld*> World();
  /// `path` resolved against base_dir unless absolute.
  std::string Resolve(const std::string& path) const;
  /// When recorded sequences started playing (the first call's clock time): every replayed
  /// device plays from it, so a camera and a 3D sensor replaying one recording show the same
  /// frame at the same stamp.
  int64_t PlaybackStartNs();

  std::shared_ptr<SimWorld> world;
  int64_t playback_start_ns = 0;
};

/// The built rig. Thread safety: nothing is added or replaced after BuildRig, so every accessor
/// may be called from any thread; the devices keep the contract of devices.h. Lifetimes: the rig
/// owns the model, clock, joint store, gate and devices, and destroys the devices first (members
/// are declared in that order); pointers it hands out are valid while it lives.
class Rig {
 public:
  ~Rig();
  const RigDescription& description() const { return description_; }
  const robot_model::RobotModel& model() const { return *model_; }
  DeviceClock& clock() { return *clock_; }
  JointStateStore& joints() { return *joints_; }
  const JointStateStore& joints() const { return *joints_; }
  MotionGate& gate() { return gate_; }
  const std::vector<DeviceEntry>& devices() const { return devices_; }

  const std::vector<std::unique_ptr<Camera>>& cameras() const { return cameras_; }
  /// The camera called `id` (empty: the first); NOT_FOUND listing the cameras.
  absl::StatusOr<Camera*> FindCamera(const std::string& id) const;
  PanTilt* pan_tilt() const { return pan_tilt_.get(); }
  /// The rig's 3D sensors, in the order the config lists them; range_sensor() is the first.
  const std::vector<std::unique_ptr<RangeSensor>>& range_sensors() const { return range_sensors_; }
  RangeSensor* range_sensor() const {
    return range_sensors_.empty() ? nullptr : range_sensors_.front().get();
  }
  /// The 3D sensor called `id` (empty: the first); NOT_FOUND listing the sensors.
  absl::StatusOr<RangeSensor*> FindRangeSensor(const std::string& id) const;
  /// The first sensor the pan-tilt unit carries (swept or pointed), which Aim points; nullptr
  /// when every sensor is fixed.
  RangeSensor* PointedSensor() const;
  Manipulator* arm() const { return arm_.get(); }
  /// The mobile base; nullptr when the robot has none.
  MobileBase* base() const { return base_.get(); }
  /// The health of the device `entry` lists (GetDiagnostics).
  DeviceHealth HealthOf(const DeviceEntry& entry) const;

 private:
  friend absl::StatusOr<std::unique_ptr<Rig>> BuildRig(const YAML::Node&, const std::string&);
  Rig() = default;

  RigDescription description_;
  std::unique_ptr<robot_model::RobotModel> model_;
  std::unique_ptr<DeviceClock> clock_;
  std::unique_ptr<JointStateStore> joints_;
  MotionGate gate_;
  RigContext context_;
  std::vector<DeviceEntry> devices_;
  std::unique_ptr<PanTilt> pan_tilt_;
  std::vector<std::unique_ptr<RangeSensor>> range_sensors_;
  std::unique_ptr<Manipulator> arm_;
  std::unique_ptr<MobileBase> base_;
  std::vector<std::unique_ptr<Camera>> cameras_;
};

/// Builds the rig from the gateway's config section (null: the built-in simulated EOD rig).
/// The section's keys replace the built-in rig's (rigs/eod_rig.yaml) one by one; with its own
/// robot.urdf_file the built-in devices are dropped. Relative paths resolve against base_dir.
/// Errors name the key or file: INVALID_ARGUMENT for bad values, NOT_FOUND for missing files.
absl::StatusOr<std::unique_ptr<Rig>> BuildRig(const YAML::Node& section,
                                              const std::string& base_dir);

}  // namespace designate::hardware
