#pragma once

// An emulated FLIR pan-tilt unit speaking its ASCII command set (hardware_gateway/real/
// ptu_protocol.h) with the limits, resolution and motion of a configured unit: each axis
// accelerates at its PA/TA rate to its PS/TS speed and stops at its target, in real time.
// Echo and verbose feedback are on at power-up, as on a real unit. Faults on request: '!'
// refusals at a rate, stalls, dropped connections, positions refused near the limits.
// Thread safe: the lidar emulator reads the pose while a session runs.

#include <atomic>
#include <chrono>
#include <random>
#include <string>

#include "absl/base/thread_annotations.h"
#include "libs/common/mutex.h"

namespace designate::hardware::emulator {

struct PtuAxisSpec {
  int min_steps = -3090, max_steps = 3090;
  double arc_seconds_per_step = 185.1428;  // a PTU-D46-17.
  int max_speed = 3000;                    // steps/s (PU, TU).
  int speed = 1000, acceleration = 2000;   // steps/s, steps/s^2 at power-up.
  int start_steps = 0;
};

struct PtuFaults {
  double refusal_rate = 0;        // share of commands answered "! ..." for no reason.
  int stall_after_commands = -1;  // stop answering (connection kept) after this many.
  int drop_after_commands = -1;   // close the connection after this many (once).
  int limit_margin_steps = 0;     // refuse positions this close to a limit.
};

class PtuEmulator {
 public:
  PtuEmulator(PtuAxisSpec pan, PtuAxisSpec tilt, uint64_t seed = 1);

  /// One connection's session (EmulatorServer::Session).
  void Serve(int fd, const std::atomic<bool>& stop);

  void SetFaults(const PtuFaults& faults);
  /// The axes' angles now, rad (steps times resolution).
  void Angles(double* pan_rad, double* tilt_rad);
  int64_t commands() const { return commands_; }

 private:
  struct Axis {
    PtuAxisSpec spec;
    double position = 0, velocity = 0;  // steps, steps/s.
    int target = 0, speed = 0, acceleration = 0;
    int pending = 0;  // slaved mode: the target A will start.
    void Advance(double dt);
    bool Reached() const { return std::abs(position - target) < 0.5 && std::abs(velocity) < 1e-6; }
  };

  void AdvanceLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  /// The reply to one command token, without CR LF; empty for A (answered when motion ends).
  std::string Execute(const std::string& token, bool* await);

  Mutex mutex_;
  Axis axes_[2] ABSL_GUARDED_BY(mutex_);
  bool echo_ ABSL_GUARDED_BY(mutex_) = true;
  bool verbose_ ABSL_GUARDED_BY(mutex_) = true;
  bool slaved_ ABSL_GUARDED_BY(mutex_) = false;
  PtuFaults faults_ ABSL_GUARDED_BY(mutex_);
  std::mt19937_64 rng_ ABSL_GUARDED_BY(mutex_);
  std::chrono::steady_clock::time_point last_ ABSL_GUARDED_BY(mutex_);
  std::atomic<int64_t> commands_{0};
  int64_t session_commands_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace designate::hardware::emulator
