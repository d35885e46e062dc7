// The FLIR (Directed Perception) pan-tilt unit (driver "flir_ptu"): PTU-D46, D48 and E46 over
// TCP (E-series, port 4000) or a serial line, in their ASCII command set (ptu_protocol.h).
//
// On connecting: echo off (ED), terse feedback (FT), immediate execution (I); the resolution
// (PR, TR) and the factory limits (PN, PX, TN, TX) are read from the unit, never configured, and
// the axes' usable range is the URDF's limits within the unit's. Acceleration is set (PA, TA)
// from `max_acceleration`. A move sets the speeds (PS, TS) from the URDF's velocity limits (the
// tilt's capped by the caller), commands both positions (PP, TP), then polls them every control
// period into the joint store (so a lidar's lines get the pose at their time), checking Stop
// each time: Stop halts the unit (H) within one period. A '!' reply becomes an error naming the
// axis and the unit's words. A lost or silent unit: UNAVAILABLE or DEADLINE_EXCEEDED naming it;
// the next command reconnects, after a backoff that doubles up to `reconnect_max_s`. Between
// moves a thread reads the positions every `idle_poll_s`, so a unit that goes away shows DOWN
// in Health() without waiting for a command.
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/pan_tilt_axis.h"
#include "hardware_gateway/real/byte_stream.h"
#include "hardware_gateway/real/endpoint_config.h"
#include "hardware_gateway/real/ptu_protocol.h"
#include "hardware_gateway/real/reconnect.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

using Steady = std::chrono::steady_clock;

struct PtuOptions {
  StreamEndpoint endpoint;
  double control_period_s = 0.02;
  double max_acceleration = 2.0;  // rad/s^2.
  double timeout_s = 1.0;
  double reconnect_max_s = 5.0;
  double idle_poll_s = 1.0;                   // 0: no polling between moves.
  int pan_direction = 1, tilt_direction = 1;  // URDF joint angle = direction * steps * resolution.
};

/// What the unit said about itself.
struct UnitAxis {
  double rad_per_step = 0;
  int min_steps = 0, max_steps = 0;
};

class FlirPtu final : public PanTilt {
 public:
  FlirPtu(std::string id, PanTiltAxis pan, PanTiltAxis tilt, PtuOptions options,
          RigContext& context)
      : id_(std::move(id)),
        configured_{std::move(pan), std::move(tilt)},
        options_(std::move(options)),
        clock_(context.clock),
        joints_(context.joints),
        gate_(context.gate) {
    axes_[0] = configured_[0];
    axes_[1] = configured_[1];
  }

  const std::string& id() const override { return id_; }
  const std::string& pan_joint() const override { return axes_[0].joint; }
  const std::string& tilt_joint() const override { return axes_[1].joint; }
  robot_model::JointLimits pan_limits() const override { return Limits(0); }
  robot_model::JointLimits tilt_limits() const override { return Limits(1); }
  DeviceHealth Health() const override { return health_.Snapshot(); }

  PanTiltState State() const override {
    const JointSnapshot s = joints_->Get();
    return {s.positions[axes_[0].index], s.positions[axes_[1].index],
            s.velocities[axes_[0].index] != 0 || s.velocities[axes_[1].index] != 0};
  }

  ~FlirPtu() override {
    stop_ = true;
    if (watch_.joinable()) watch_.join();
  }

  /// Connects once at start so the limits are the unit's from the first call (a unit that is
  /// not there yet is connected on first use), then watches the idle unit: every
  /// `idle_poll_s` without a move, its positions are read, so a unit that goes away (or is
  /// moved by hand) shows in the joint store and in Health() before the next command.
  void Start() {
    {
      std::lock_guard io(io_);
      (void)EnsureConnected();
    }
    if (options_.idle_poll_s > 0) watch_ = std::thread([this] { WatchIdle(); });
  }

  absl::StatusOr<double> MoveTo(double pan, double tilt, double max_tilt_velocity,
                                double tick_period_s, const PanTiltTick& tick) override {
    std::unique_lock busy(motion_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("pan-tilt unit '", id_, "' is already moving"));
    std::lock_guard io(io_);
    if (absl::Status s = EnsureConnected(); !s.ok()) return s;
    {
      std::lock_guard lock(limits_);
      if (absl::Status s = axes_[0].CheckTarget("pan", pan); !s.ok()) return s;
      if (absl::Status s = axes_[1].CheckTarget("tilt", tilt); !s.ok()) return s;
    }
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    const Steady::time_point start = Steady::now();
    const double tilt_speed = max_tilt_velocity > 0
                                  ? std::min(max_tilt_velocity, axes_[1].limits.velocity)
                                  : axes_[1].limits.velocity;
    const int target[2] = {ToSteps(0, pan), ToSteps(1, tilt)};
    if (absl::Status s = Send(absl::StrFormat("PS%d TS%d ", SpeedSteps(0, axes_[0].limits.velocity),
                                              SpeedSteps(1, tilt_speed)),
                              2, "setting the speeds");
        !s.ok()) {
      return s;
    }
    for (int a = 0; a < 2; ++a) {
      absl::StatusOr<ptu::Response> r =
          Exchange(absl::StrFormat("%cP%d ", a == 0 ? 'P' : 'T', target[a]));
      if (!r.ok()) return r.status();
      if (!r->ok) {
        (void)Exchange("H ");
        return absl::InvalidArgumentError(absl::StrCat(
            "pan-tilt unit '", id_, "' refused ", a == 0 ? "pan " : "tilt ", a == 0 ? pan : tilt,
            " rad (joint '", axes_[a].joint, "', ", target[a], " steps): ", r->text));
      }
    }
    const double period = tick_period_s > 0 ? tick_period_s : options_.control_period_s;
    const PanTiltState from = State();
    const double expected = std::max(std::abs(pan - from.pan) / axes_[0].limits.velocity,
                                     std::abs(tilt - from.tilt) / tilt_speed);
    const Steady::time_point give_up =
        start + SteadySeconds(2 * expected + 1.0 + 2 * options_.timeout_s);
    for (Steady::time_point next = Steady::now();;) {
      if (gate_->stopped()) {
        (void)Halt();
        return absl::AbortedError(absl::StrCat("pan-tilt unit '", id_, "' stopped by Stop"));
      }
      absl::StatusOr<std::array<int, 2>> at = ReadPositions();
      if (!at.ok()) return at.status();
      health_.Tick(clock_->NowNs());
      if (tick && !tick(State(), clock_->NowNs())) {
        (void)Halt();
        return absl::CancelledError(absl::StrCat("pan-tilt motion of '", id_, "' cancelled"));
      }
      if (std::abs((*at)[0] - target[0]) <= 1 && std::abs((*at)[1] - target[1]) <= 1) break;
      if (Steady::now() > give_up) {
        (void)Halt();
        health_.Error("did not reach its target in time", clock_->NowNs(), "timeouts");
        return absl::DeadlineExceededError(
            absl::StrCat("pan-tilt unit '", id_, "' (flir_ptu, ", options_.endpoint.ToString(),
                         ") did not reach pan ", pan, ", tilt ", tilt, " rad in time"));
      }
      next += SteadySeconds(period);
      std::this_thread::sleep_until(next);
    }
    Hold();
    return std::chrono::duration<double>(Steady::now() - start).count();
  }

 private:
  void WatchIdle() {
    while (!stop_) {
      SleepUnlessStopped(options_.idle_poll_s, stop_);
      // Only the I/O lock, and only when free: a move holds it throughout (and polls the unit
      // itself), and a move that starts now waits one poll at most, never refused as busy.
      std::unique_lock io(io_, std::try_to_lock);
      if (stop_ || !io.owns_lock()) continue;
      if (EnsureConnected().ok()) (void)ReadPositions();
    }
  }

  robot_model::JointLimits Limits(int a) const {
    std::lock_guard lock(limits_);
    return axes_[a].limits;
  }

  std::string Name() const {
    return absl::StrCat("pan-tilt unit '", id_, "' (flir_ptu, ", options_.endpoint.ToString(), ")");
  }

  /// A target within the limits in steps; one in the band between the URDF's limit and the
  /// unit's last step (see Connect) goes to that last step.
  int ToSteps(int a, double rad) const {
    const int dir = a == 0 ? options_.pan_direction : options_.tilt_direction;
    const auto steps = static_cast<int>(std::lround(dir * rad / unit_[a].rad_per_step));
    return std::clamp(steps, unit_[a].min_steps, unit_[a].max_steps);
  }
  double ToRad(int a, int steps) const {
    const int dir = a == 0 ? options_.pan_direction : options_.tilt_direction;
    return dir * steps * unit_[a].rad_per_step;
  }
  int SpeedSteps(int a, double rad_per_s) const {
    return std::max(1, static_cast<int>(std::lround(rad_per_s / unit_[a].rad_per_step)));
  }

  /// Drops the connection after a transport failure; the error names the unit.
  absl::Status Lost(const absl::Status& why, const std::string& doing) {
    stream_.reset();
    const std::string what = absl::StrCat(doing, ": ", why.message());
    const bool timeout = why.code() == absl::StatusCode::kDeadlineExceeded;
    health_.Error(what, clock_->NowNs(), timeout ? "timeouts" : "disconnects");
    health_.SetState(DeviceHealth::State::kDown, what);
    return absl::Status(
        timeout ? absl::StatusCode::kDeadlineExceeded : absl::StatusCode::kUnavailable,
        absl::StrCat(Name(), " ", timeout ? "did not answer within " : "failed ",
                     timeout ? absl::StrCat(options_.timeout_s, " s ") : "", what));
  }

  Steady::time_point Deadline() const { return Steady::now() + SteadySeconds(options_.timeout_s); }

  /// One command, one reply line (limit reports "!P"/"!T" skipped and counted).
  absl::StatusOr<ptu::Response> Exchange(const std::string& command) {
    if (stream_ == nullptr)
      return absl::UnavailableError(absl::StrCat(Name(), " is not connected"));
    if (absl::Status s = stream_->Write(command); !s.ok()) return Lost(s, "sending " + command);
    absl::StatusOr<ptu::Response> r =
        ReadResponse(Deadline(), absl::StrCat("awaiting the reply to '", command, "'"));
    if (r.ok() && !r->ok) {
      health_.Error(absl::StrCat("'", command, "' refused: ", r->text), clock_->NowNs(),
                    "refusals");
    }
    return r;
  }

  /// The next reply line: limit reports ("!P", "!T") are counted and skipped, as are echo and
  /// noise; a lost or silent unit drops the connection (Lost, naming `doing`).
  absl::StatusOr<ptu::Response> ReadResponse(Steady::time_point deadline,
                                             const std::string& doing) {
    for (;;) {
      absl::StatusOr<std::string> line = stream_->ReadLine(deadline);
      if (!line.ok()) return Lost(line.status(), doing);
      if (ptu::IsLimitReport(*line)) {
        health_.Count("limit_hits");
        continue;
      }
      if (line->find_first_of("*!") == std::string::npos) continue;  // echo or noise alone.
      absl::StatusOr<ptu::Response> r = ptu::ParseResponse(*line);
      if (r.ok()) return r;
    }
  }

  /// Several commands in one write, `replies` lines read back; a refusal is FAILED_PRECONDITION.
  absl::Status Send(const std::string& commands, int replies, const std::string& doing) {
    if (stream_ == nullptr)
      return absl::UnavailableError(absl::StrCat(Name(), " is not connected"));
    if (absl::Status s = stream_->Write(commands); !s.ok()) return Lost(s, doing);
    const Steady::time_point deadline = Deadline();
    std::string refused;
    for (int got = 0; got < replies; ++got) {
      absl::StatusOr<ptu::Response> r = ReadResponse(deadline, doing);
      if (!r.ok()) return r.status();
      if (!r->ok && refused.empty()) refused = r->text;
    }
    if (!refused.empty())
      return absl::FailedPreconditionError(absl::StrCat(Name(), " refused ", doing, ": ", refused));
    return absl::OkStatus();
  }

  absl::StatusOr<double> Query(const std::string& command) {
    absl::StatusOr<ptu::Response> r = Exchange(command + " ");
    if (!r.ok()) return r.status();
    if (!r->ok)
      return absl::FailedPreconditionError(
          absl::StrCat(Name(), " refused '", command, "': ", r->text));
    absl::StatusOr<double> v = ptu::LastNumber(r->text);
    if (!v.ok())
      return absl::InternalError(
          absl::StrCat(Name(), " answered '", command, "' with '", r->text, "'"));
    return *v;
  }

  absl::StatusOr<std::array<int, 2>> ReadPositions() {
    const int64_t sent = clock_->NowNs();
    absl::StatusOr<double> p = Query("PP");
    if (!p.ok()) return p.status();
    absl::StatusOr<double> t = Query("TP");
    if (!t.ok()) return t.status();
    const int64_t stamp = sent + (clock_->NowNs() - sent) / 2;
    const std::array<int, 2> steps = {static_cast<int>(*p), static_cast<int>(*t)};
    const Eigen::Vector2d q(ToRad(0, steps[0]), ToRad(1, steps[1]));
    const JointSnapshot before = joints_->Get();
    const Eigen::Vector2d q0(before.positions[axes_[0].index], before.positions[axes_[1].index]);
    const double dt = (stamp - before.stamp_ns) * 1e-9;
    const Eigen::Vector2d v = dt > 1e-4 ? Eigen::Vector2d((q - q0) / dt) : Eigen::Vector2d::Zero();
    joints_->Set({axes_[0].index, axes_[1].index}, q, v);
    return steps;
  }

  absl::Status Halt() {
    absl::StatusOr<ptu::Response> r = Exchange("H ");
    if (r.ok()) (void)ReadPositions();
    Hold();
    return r.status();
  }

  void Hold() {
    const PanTiltState s = State();
    joints_->Set({axes_[0].index, axes_[1].index}, Eigen::Vector2d(s.pan, s.tilt),
                 Eigen::Vector2d::Zero());
  }

  absl::Status EnsureConnected() {
    if (stream_ != nullptr) return absl::OkStatus();
    const Steady::time_point now = Steady::now();
    if (now < next_attempt_) {
      return absl::UnavailableError(
          absl::StrCat(Name(), " is not connected (", last_failure_, "); next attempt in ",
                       std::chrono::duration<double>(next_attempt_ - now).count(), " s"));
    }
    absl::Status s = Connect();
    if (s.ok()) {
      backoff_.Reset();
      if (connected_once_) health_.Count("reconnects");
      connected_once_ = true;
      return s;
    }
    stream_.reset();
    next_attempt_ = Steady::now() + SteadySeconds(backoff_.Next());
    last_failure_ = std::string(s.message());
    health_.Error(last_failure_, clock_->NowNs());
    health_.SetState(DeviceHealth::State::kDown, last_failure_);
    return s;
  }

  absl::Status Connect() {
    absl::StatusOr<std::unique_ptr<ByteStream>> stream = OpenStream(
        options_.endpoint, std::chrono::milliseconds(static_cast<int>(options_.timeout_s * 1000)));
    if (!stream.ok())
      return absl::UnavailableError(absl::StrCat(Name(), ": ", stream.status().message()));
    stream_ = *std::move(stream);
    stream_->DiscardInput();
    if (absl::Status s = Send("ED FT I ", 3, "the set-up (ED FT I)"); !s.ok()) return s;
    UnitAxis unit[2];
    for (int a = 0; a < 2; ++a) {
      const char axis = a == 0 ? 'P' : 'T';
      absl::StatusOr<double> res = Query(absl::StrCat(std::string(1, axis), "R"));
      absl::StatusOr<double> lo = Query(absl::StrCat(std::string(1, axis), "N"));
      absl::StatusOr<double> hi = Query(absl::StrCat(std::string(1, axis), "X"));
      for (const auto* v : {&res, &lo, &hi}) {
        if (!v->ok()) return v->status();
      }
      if (!(*res > 0) || *hi < *lo) {
        return absl::FailedPreconditionError(absl::StrCat(Name(), " reported resolution ", *res,
                                                          " arc s and limits ", *lo, "..", *hi));
      }
      unit[a] = {ptu::ArcSecondsToRadians(*res), static_cast<int>(*lo), static_cast<int>(*hi)};
    }
    {
      std::lock_guard lock(limits_);
      for (int a = 0; a < 2; ++a) {
        unit_[a] = unit[a];
        const int dir = a == 0 ? options_.pan_direction : options_.tilt_direction;
        double lo = dir * unit[a].min_steps * unit[a].rad_per_step;
        double hi = dir * unit[a].max_steps * unit[a].rad_per_step;
        if (lo > hi) std::swap(lo, hi);
        // A unit's limit at most a step inside the URDF's is the URDF's rounded to whole steps:
        // the URDF's stands (a planner's window at it stays valid) and ToSteps takes it to the
        // unit's last step. A unit that stops earlier narrows the axis.
        const double step = unit[a].rad_per_step, urdf_lo = configured_[a].limits.lower,
                     urdf_hi = configured_[a].limits.upper;
        axes_[a].limits.lower = lo - urdf_lo <= step ? urdf_lo : lo;
        axes_[a].limits.upper = urdf_hi - hi <= step ? urdf_hi : hi;
      }
    }
    if (absl::Status s =
            Send(absl::StrFormat("PA%d TA%d ", SpeedSteps(0, options_.max_acceleration),
                                 SpeedSteps(1, options_.max_acceleration)),
                 2, "setting the accelerations");
        !s.ok()) {
      return s;
    }
    absl::StatusOr<std::array<int, 2>> at = ReadPositions();
    if (!at.ok()) return at.status();
    Hold();
    health_.SetState(
        DeviceHealth::State::kOk,
        absl::StrFormat("connected to %s; %.4f deg/step pan, %.4f tilt",
                        options_.endpoint.ToString(), unit_[0].rad_per_step * 180 / M_PI,
                        unit_[1].rad_per_step * 180 / M_PI));
    return absl::OkStatus();
  }

  const std::string id_;
  const PanTiltAxis configured_[2];
  const PtuOptions options_;
  DeviceClock* clock_;
  JointStateStore* joints_;
  MotionGate* gate_;
  HealthRecorder health_;

  // axes_ and unit_ are written on connect under io_ and limits_ both, and read under either
  // (a move holds io_; Limits() takes limits_ alone). Clang's analysis cannot say "guarded by
  // either", so these two stay std::mutex, unannotated; every other lock in the project is
  // annotated (tests/layout/thread_safety_test.sh).
  mutable std::mutex limits_;
  PanTiltAxis axes_[2];
  UnitAxis unit_[2];

  std::mutex motion_;  // one MoveTo at a time.
  std::mutex io_;      // the stream and the connection state below.
  std::unique_ptr<ByteStream> stream_;
  bool connected_once_ = false;
  Backoff backoff_{0.1, options_.reconnect_max_s};
  Steady::time_point next_attempt_{};
  std::string last_failure_;

  std::atomic<bool> stop_{false};
  std::thread watch_;  // WatchIdle; last, so it starts and stops with everything above alive.
};

absl::StatusOr<std::unique_ptr<PanTilt>> MakeFlirPtu(const config::ConfigNode& node,
                                                     RigContext& context) {
  std::vector<std::string> keys = {"id",
                                   "driver",
                                   "pan_joint",
                                   "tilt_joint",
                                   "control_period_s",
                                   "max_acceleration",
                                   "timeout_s",
                                   "reconnect_max_s",
                                   "idle_poll_s",
                                   "pan_direction",
                                   "tilt_direction"};
  keys.insert(keys.end(), kEndpointKeys.begin(), kEndpointKeys.end());
  if (absl::Status s = node.CheckKeys(keys); !s.ok()) return s;
  absl::StatusOr<std::string> id = node.String("id", "ptu");
  if (!id.ok()) return id.status();
  PtuOptions o;
  absl::StatusOr<StreamEndpoint> endpoint = ReadEndpoint(node, 4000, 9600);
  if (!endpoint.ok()) return endpoint.status();
  o.endpoint = *endpoint;
  if (absl::Status s = node.ReadInRange({{"control_period_s", &o.control_period_s, 0.002, 1},
                                         {"max_acceleration", &o.max_acceleration, 0.01, 100},
                                         {"timeout_s", &o.timeout_s, 0.01, 60},
                                         {"reconnect_max_s", &o.reconnect_max_s, 0.1, 600},
                                         {"idle_poll_s", &o.idle_poll_s, 0, 60}});
      !s.ok()) {
    return s;
  }
  for (const auto& [key, dir] : {std::pair{"pan_direction", &o.pan_direction},
                                 std::pair{"tilt_direction", &o.tilt_direction}}) {
    absl::StatusOr<int> v = node.Int(key, 1);
    if (!v.ok()) return v.status();
    if (*v != 1 && *v != -1) return node.Error(key, "must be 1 or -1");
    *dir = *v;
  }
  absl::StatusOr<PanTiltAxis> pan = ReadPanTiltAxis(node, "pan_joint", context);
  if (!pan.ok()) return pan.status();
  absl::StatusOr<PanTiltAxis> tilt = ReadPanTiltAxis(node, "tilt_joint", context);
  if (!tilt.ok()) return tilt.status();
  auto ptu = std::make_unique<FlirPtu>(*id, *pan, *tilt, o, context);
  ptu->Start();
  return ptu;
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(PanTilt, "flir_ptu", MakeFlirPtu);

}  // namespace designate::hardware
