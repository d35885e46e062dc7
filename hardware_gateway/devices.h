#pragma once

// The device interfaces of the hardware gateway. Everything above the gateway sees devices only
// through these, so a simulated, replayed or real device behaves the same to it. Drivers
// implement them and register a factory by name (driver_registry.h).
//
// Frames: W is the URDF's root link frame. Units: SI (m, rad, s); stamps are ns of the rig clock.
// Motion calls block until the motion ends; every one checks the rig's MotionGate each control
// period, halts when it is stopped, and returns ABORTED then.
//
// The contract every driver keeps (the gateway service relies on it):
// - Thread safety: the gateway serves RPCs on several threads, so every method may be called from
//   several threads at once. Getters, State() and Capture() never wait for a motion to end. One
//   motion per device at a time: a MoveTo, Sweep or Execute while another runs on the same device
//   answers ABORTED at once and changes nothing.
// - Lifetimes: the Rig owns its devices and destroys them before the clock, joint store and motion
//   gate of its RigContext, which devices borrow. Callbacks (on_line, tick, on_progress) run on
//   the calling thread during the call and are not kept after it returns.
// - Errors: absl::Status with the canonical code; an exception from a driver's library (OpenCV,
//   PCL) is caught inside the driver.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "hardware_gateway/device_health.h"
#include "hardware_gateway/joint_state_store.h"
#include "libs/camera/camera_model.h"
#include "libs/geometry/planar_drive.h"
#include "libs/geometry/sensor_view.h"
#include "libs/robot_model/robot_model.h"

namespace designate::hardware {

struct CameraImage {
  std::string jpeg;      // JPEG bytes.
  int width = 0;         // pixels.
  int height = 0;        // pixels.
  int64_t stamp_ns = 0;  // capture time.
};

/// A calibrated camera. Capture() returns the newest frame; it may be called from several threads.
class Camera {
 public:
  virtual ~Camera() = default;
  virtual const std::string& id() const = 0;
  /// The optical frame (a URDF link): +z forward, +x right, +y down.
  virtual const std::string& frame_id() const = 0;
  virtual const camera::CameraCalibration& calibration() const = 0;
  virtual double rate_hz() const = 0;
  /// The frame captured now.
  virtual absl::StatusOr<CameraImage> Capture() = 0;
  /// Connection state, measured rate, error counters (GetDiagnostics). A device without a
  /// connection (simulated, replayed) is always ok.
  virtual DeviceHealth Health() const { return {.detail = "no connection to watch"}; }
};

/// What one Sweep covers: the part of the pan-tilt range at a pan, and the earliest time its
/// frame may start. (perception::ScanWindow is the planned window, with whether it was clamped at
/// a tilt limit; this is the command a sensor is given.)
struct SweepWindow {
  double pan = 0.0;       // rad.
  double tilt_min = 0.0;  // rad.
  double tilt_max = 0.0;  // rad.
  // A frame sensor's frame starts no earlier than this (the clicked camera frame's stamp); a
  // live sensor takes its next frame anyway, a recording the frame that was showing then.
  // 0: now.
  int64_t not_before_ns = 0;
};

/// One line of a 3D sensor: points in the sensor frame S and the pose of S in W when it was
/// taken, with every joint at that time.
struct ScanLine {
  int64_t stamp_ns = 0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> p_SP_S;  // m.
  JointSnapshot joints;
};

/// A 3D sensor that delivers scan lines: a 2D lidar swept by the pan-tilt unit (kSwept2d), a depth
/// camera or 3D lidar fixed to a link (kFixed3d) or carried by the pan-tilt unit (kPointed3d), a
/// replayed recording. One Sweep at a time.
class RangeSensor {
 public:
  virtual ~RangeSensor() = default;
  virtual const std::string& id() const = 0;
  virtual const std::string& frame_id() const = 0;  // sensor frame S (a URDF link).
  virtual geometry::SensorKind kind() const = 0;
  /// The URDF link S is fixed to, and S's pose in it (a simulated sensor: S's own link).
  virtual std::string mount_link() const { return frame_id(); }
  virtual Eigen::Isometry3d X_LS() const { return Eigen::Isometry3d::Identity(); }
  /// What one frame sees from S (a swept 2D scanner: one line's fan).
  virtual const geometry::FieldOfView& view() const = 0;
  virtual SweepWindow DefaultWindow() const = 0;
  /// kSwept2d: sweeps the PTU over `window`; kPointed3d: points the PTU at the window's centre,
  /// then takes one frame; kFixed3d and kContinuous3d: take one frame that starts now (at
  /// window.not_before_ns), whatever the window. The gateway streams a kContinuous3d sensor by
  /// calling Sweep again and again.
  /// Hands each line (a frame comes in several) to `on_line` as it is taken; a false return ends
  /// the sweep early (CANCELLED). Returns the device time the sweep took, in seconds.
  virtual absl::StatusOr<double> Sweep(const SweepWindow& window,
                                       const std::function<bool(ScanLine)>& on_line) = 0;
  /// Connection state, measured rate, error counters (GetDiagnostics). A device without a
  /// connection (simulated, replayed) is always ok.
  virtual DeviceHealth Health() const { return {.detail = "no connection to watch"}; }
};

struct PanTiltState {
  double pan = 0.0, tilt = 0.0;  // rad.
  bool moving = false;
};

/// Called every control period of a pan-tilt motion with the state then; false stops the motion
/// (the call returns CANCELLED).
using PanTiltTick = std::function<bool(const PanTiltState&, int64_t stamp_ns)>;

/// A pan-tilt unit (two joints of the URDF). One MoveTo at a time; State() any time.
class PanTilt {
 public:
  virtual ~PanTilt() = default;
  virtual const std::string& id() const = 0;
  virtual const std::string& pan_joint() const = 0;
  virtual const std::string& tilt_joint() const = 0;
  virtual robot_model::JointLimits pan_limits() const = 0;
  virtual robot_model::JointLimits tilt_limits() const = 0;
  virtual PanTiltState State() const = 0;
  /// Moves both axes to the target within their velocity and acceleration limits (the tilt speed
  /// additionally capped by `max_tilt_velocity` when > 0), calling `tick` every `tick_period_s`
  /// of device time when given. Targets outside the limits: INVALID_ARGUMENT naming the axis.
  /// Returns the device time taken, in seconds.
  virtual absl::StatusOr<double> MoveTo(double pan, double tilt, double max_tilt_velocity = 0.0,
                                        double tick_period_s = 0.0,
                                        const PanTiltTick& tick = {}) = 0;
  /// Connection state, measured rate, error counters (GetDiagnostics). A device without a
  /// connection (simulated, replayed) is always ok.
  virtual DeviceHealth Health() const { return {.detail = "no connection to watch"}; }
};

/// A time-parameterised path for some of the arm's joints.
struct ArmTrajectory {
  std::vector<std::string> joint_names;
  std::vector<double> times_s;             // from the start, strictly increasing, >= 0.
  std::vector<Eigen::VectorXd> positions;  // one per time, one entry per joint name.
};

struct ArmProgress {
  double fraction = 0.0;  // of the trajectory's duration.
  JointSnapshot joints;
};

/// The arm. One Execute at a time; Validate() and moving() any time.
class Manipulator {
 public:
  virtual ~Manipulator() = default;
  virtual const std::string& id() const = 0;
  virtual const std::vector<std::string>& joint_names() const = 0;  // base to tip.
  virtual double control_period_s() const = 0;
  /// OK when `trajectory` can run from the arm's current state: known joints, positions within
  /// limits, speeds within the velocity limits. INVALID_ARGUMENT names the joint and the value.
  virtual absl::Status Validate(const ArmTrajectory& trajectory) const = 0;
  /// Validates, then follows the trajectory, reporting progress every control period; a false
  /// return from `on_progress` (the client went away) stops the arm at once (CANCELLED).
  /// Another trajectory running: ABORTED.
  virtual absl::Status Execute(const ArmTrajectory& trajectory,
                               const std::function<bool(const ArmProgress&)>& on_progress) = 0;
  virtual bool moving() const = 0;
  /// Connection state, measured rate, error counters (GetDiagnostics). A device without a
  /// connection (simulated, replayed) is always ok.
  virtual DeviceHealth Health() const { return {.detail = "no connection to watch"}; }
};

/// A planar pose of the base link in the odometry frame O (m, rad), and the base's limits.
using geometry::BaseLimits;
using geometry::Pose2d;

/// The base's odometry: where it stands, how fast it goes, and how sure that is.
struct BaseState {
  int64_t stamp_ns = 0;
  Pose2d pose;
  double forward_mps = 0.0, yaw_rate_rps = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // over (x, y, yaw).
  bool moving = false;
};

/// Called every control period of a drive with the fraction done and the state then; false stops
/// the base at once (the call returns CANCELLED).
using BaseTick = std::function<bool(double fraction, const BaseState&)>;

/// A planar mobile base carrying the whole robot. The URDF holds it as the joints x, y, yaw from
/// the odometry frame to base_link (joint_names()); the driver writes them to the joint store, so
/// every frame on the robot follows the base. One drive at a time; State() any time.
class MobileBase {
 public:
  virtual ~MobileBase() = default;
  virtual const std::string& id() const = 0;
  virtual const std::string& odom_frame() const = 0;
  virtual const std::string& base_link() const = 0;
  virtual const std::vector<std::string>& joint_names() const = 0;  // x, y, yaw.
  /// The outline on the ground in base_link (m), counter-clockwise.
  virtual const std::vector<Eigen::Vector2d>& footprint() const = 0;
  virtual const BaseLimits& limits() const = 0;
  virtual double control_period_s() const = 0;
  /// A velocity command lasts at most this long unless sent again.
  virtual double watchdog_s() const = 0;
  /// The farthest one DriveTo may go, m.
  virtual double max_drive_m() const = 0;
  virtual BaseState State() const = 0;
  /// Turns toward `goal`, drives straight to it and turns to its heading within the limits,
  /// calling `tick` every control period. INVALID_ARGUMENT for a goal not finite or farther than
  /// max_drive_m(); ABORTED on Stop or while another drive runs. Returns the device time, s.
  virtual absl::StatusOr<double> DriveTo(const Pose2d& goal, const BaseTick& tick) = 0;
  /// Drives at (forward, yaw rate) for `duration_s` (at most watchdog_s()), then stops.
  /// INVALID_ARGUMENT beyond the limits. Returns the device time, s.
  virtual absl::StatusOr<double> DriveVelocity(double forward_mps, double yaw_rate_rps,
                                               double duration_s, const BaseTick& tick) = 0;
  virtual DeviceHealth Health() const { return {.detail = "no connection to watch"}; }
};

}  // namespace designate::hardware
