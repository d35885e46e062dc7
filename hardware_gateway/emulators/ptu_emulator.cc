#include "hardware_gateway/emulators/ptu_emulator.h"

#include <cmath>
#include <thread>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "hardware_gateway/emulators/emulator_server.h"
#include "hardware_gateway/real/byte_stream.h"

namespace designate::hardware::emulator {

void PtuEmulator::Axis::Advance(double dt) {
  const double to_go = target - position;
  if (std::abs(to_go) < 1e-9 && std::abs(velocity) < 1e-9) {
    velocity = 0;
    return;
  }
  const double a = std::max(1, acceleration);
  const double direction = to_go >= 0 ? 1.0 : -1.0;
  // No faster than what still stops at the target.
  const double desired = direction * std::min<double>(speed, std::sqrt(2 * a * std::abs(to_go)));
  velocity += std::clamp(desired - velocity, -a * dt, a * dt);
  const double step = velocity * dt;
  if ((direction > 0 && step >= to_go) || (direction < 0 && step <= to_go)) {
    position = target;
    velocity = 0;
    return;
  }
  position += step;
}

PtuEmulator::PtuEmulator(PtuAxisSpec pan, PtuAxisSpec tilt, uint64_t seed)
    : rng_(seed), last_(std::chrono::steady_clock::now()) {
  const PtuAxisSpec specs[2] = {pan, tilt};
  for (int a = 0; a < 2; ++a) {
    axes_[a].spec = specs[a];
    axes_[a].position = axes_[a].target = axes_[a].pending = specs[a].start_steps;
    axes_[a].speed = specs[a].speed;
    axes_[a].acceleration = specs[a].acceleration;
  }
}

void PtuEmulator::SetFaults(const PtuFaults& faults) {
  MutexLock lock(&mutex_);
  faults_ = faults;
  session_commands_ = 0;
}

void PtuEmulator::AdvanceLocked() {
  const auto now = std::chrono::steady_clock::now();
  double dt = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  while (dt > 0) {
    const double h = std::min(dt, 1e-3);
    for (Axis& axis : axes_) axis.Advance(h);
    dt -= h;
  }
}

void PtuEmulator::Angles(double* pan_rad, double* tilt_rad) {
  MutexLock lock(&mutex_);
  AdvanceLocked();
  const double k = M_PI / (180.0 * 3600.0);
  *pan_rad = axes_[0].position * axes_[0].spec.arc_seconds_per_step * k;
  *tilt_rad = axes_[1].position * axes_[1].spec.arc_seconds_per_step * k;
}

std::string PtuEmulator::Execute(const std::string& raw, bool* await) {
  MutexLock lock(&mutex_);
  AdvanceLocked();
  const std::string token = absl::AsciiStrToUpper(raw);
  size_t letters = 0;
  while (letters < token.size() && absl::ascii_isalpha(static_cast<unsigned char>(token[letters])))
    ++letters;
  const std::string cmd = token.substr(0, letters);
  const std::string arg = token.substr(letters);
  int value = 0;
  const bool has_value = !arg.empty();
  if (has_value && !absl::SimpleAtoi(arg, &value)) return "! Illegal argument";
  if (faults_.refusal_rate > 0 &&
      std::uniform_real_distribution<double>(0, 1)(rng_) < faults_.refusal_rate)
    return "! Fault injected by the emulator";
  const bool verbose = verbose_;
  const auto query = [verbose](const std::string& words, double v) {
    const std::string number = std::abs(v - std::round(v)) < 1e-9
                                   ? absl::StrCat(static_cast<int64_t>(std::llround(v)))
                                   : absl::StrCat(v);
    return verbose ? absl::StrCat("* ", words, " ", number) : absl::StrCat("* ", number);
  };
  if (cmd.size() == 2 && (cmd[0] == 'P' || cmd[0] == 'T')) {
    Axis& axis = axes_[cmd[0] == 'P' ? 0 : 1];
    const std::string name = cmd[0] == 'P' ? "Pan" : "Tilt";
    switch (cmd[1]) {
      case 'P':
      case 'O': {
        if (!has_value) {
          if (cmd[1] == 'O') return "! Illegal command";
          return query(absl::StrCat("Current ", name, " position is"), std::round(axis.position));
        }
        const int target = cmd[1] == 'O' ? axis.target + value : value;
        if (target > axis.spec.max_steps - faults_.limit_margin_steps)
          return absl::StrCat("! Maximum allowable ", name, " position is ",
                              axis.spec.max_steps - faults_.limit_margin_steps);
        if (target < axis.spec.min_steps + faults_.limit_margin_steps)
          return absl::StrCat("! Minimum allowable ", name, " position is ",
                              axis.spec.min_steps + faults_.limit_margin_steps);
        axis.pending = target;
        if (!slaved_) axis.target = target;
        return "*";
      }
      case 'D':
        return query(absl::StrCat("Desired ", name, " position is"), axis.target);
      case 'S':
        if (!has_value) return query(absl::StrCat(name, " speed is"), axis.speed);
        if (std::abs(value) > axis.spec.max_speed)
          return absl::StrCat("! Maximum allowable ", name, " speed is ", axis.spec.max_speed);
        axis.speed = std::abs(value);
        return "*";
      case 'A':
        if (!has_value) return query(absl::StrCat(name, " acceleration is"), axis.acceleration);
        if (value <= 0) return "! Illegal argument";
        axis.acceleration = value;
        return "*";
      case 'U':
        return query(absl::StrCat("Maximum ", name, " speed is"), axis.spec.max_speed);
      case 'R':
        return query(absl::StrCat(name, " resolution is"), axis.spec.arc_seconds_per_step);
      case 'N':
        return query(absl::StrCat("Minimum ", name, " position is"), axis.spec.min_steps);
      case 'X':
        return query(absl::StrCat("Maximum ", name, " position is"), axis.spec.max_steps);
      default:
        break;
    }
  }
  if (cmd == "H" || cmd == "HP" || cmd == "HT") {
    for (int a = 0; a < 2; ++a) {
      if (cmd == "H" || (cmd == "HP" && a == 0) || (cmd == "HT" && a == 1)) {
        axes_[a].target = axes_[a].pending = static_cast<int>(std::lround(axes_[a].position));
        axes_[a].position = axes_[a].target;
        axes_[a].velocity = 0;
      }
    }
    return "*";
  }
  if (cmd == "A") {
    for (Axis& axis : axes_) axis.target = axis.pending;
    *await = true;
    return "*";
  }
  if (cmd == "I") return slaved_ = false, "*";
  if (cmd == "S") return slaved_ = true, "*";
  if (cmd == "FT") return verbose_ = false, "*";
  if (cmd == "FV") return verbose_ = true, "*";
  if (cmd == "ED") return echo_ = false, "*";
  if (cmd == "EE") return echo_ = true, "*";
  if (cmd == "V") return "* Pan-Tilt Controller emulator (designate), FLIR PTU command set";
  if (cmd == "R") {
    for (Axis& axis : axes_) axis.target = axis.pending = 0;
    return "*";
  }
  return "! Illegal command";
}

void PtuEmulator::Serve(int fd, const std::atomic<bool>& stop) {
  {
    MutexLock lock(&mutex_);
    session_commands_ = 0;
    echo_ = verbose_ = true;  // every connection starts as a unit powered up.
  }
  std::string buffer;
  while (!stop) {
    if (!ReadSome(fd, 20, &buffer)) return;
    for (;;) {
      const size_t end = buffer.find_first_of(" \r\n");
      if (end == std::string::npos) break;
      const std::string token = buffer.substr(0, end);
      buffer.erase(0, end + 1);
      if (token.empty()) continue;
      ++commands_;
      int64_t count;
      PtuFaults faults;
      bool echo;
      {
        MutexLock lock(&mutex_);
        count = ++session_commands_;
        faults = faults_;
        echo = echo_;
      }
      if (faults.drop_after_commands >= 0 && count > faults.drop_after_commands) {
        MutexLock lock(&mutex_);
        faults_.drop_after_commands = -1;  // once.
        return;
      }
      if (faults.stall_after_commands >= 0 && count > faults.stall_after_commands) continue;
      bool await = false;
      const std::string reply = Execute(token, &await);
      if (await) {
        for (;;) {
          {
            MutexLock lock(&mutex_);
            AdvanceLocked();
            if (axes_[0].Reached() && axes_[1].Reached()) break;
          }
          if (stop) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      }
      if (!WriteAll(fd, absl::StrCat(echo ? token + " " : "", reply, "\r\n")).ok()) return;
    }
    if (buffer.size() > 4096) buffer.clear();  // no delimiter in 4 kB: noise.
  }
}

}  // namespace designate::hardware::emulator
