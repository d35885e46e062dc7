// The Hokuyo scanning range finder in SCIP 2.0 (driver "hokuyo_scip2"): Ethernet models
// (UTM-30LX-EW, ...) over TCP, port 10940, and serial or USB-ACM models (URG-04LX, ...), swept by
// the rig's pan-tilt unit.
//
// A reader thread keeps the sensor streaming: connect, switch to SCIP 2.0, stop any running
// measurement (QT), identify the sensor (VV, PP, II: model, steps, angular resolution, scan
// period; never from config), synchronise its clock (TM0, TM1 exchanges, TM2; sensor_clock.h),
// laser on (BM), then continuous distance (MD, or ME with intensity) over the whole field. Each
// scan's sums are checked (a bad one drops the scan and counts it), its stamp mapped to host time.
// A drop, a stall longer than `timeout_s` or a run of garbage ends the connection; the thread
// reconnects with a backoff that doubles up to `reconnect_max_s`.
//
// A Sweep moves the pan-tilt unit through the window at `scan_speed` and hands over every scan
// stamped within the motion, each with the joints at its own time, interpolated from the joint
// store's history (the PTU driver writes it every control period). A connection lost mid-sweep
// ends it UNAVAILABLE naming the device, a silent sensor DEADLINE_EXCEEDED within `timeout_s`;
// the PTU stops with it.
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/real/byte_stream.h"
#include "hardware_gateway/real/endpoint_config.h"
#include "hardware_gateway/real/reconnect.h"
#include "hardware_gateway/real/scip2_protocol.h"
#include "hardware_gateway/real/sensor_clock.h"
#include "hardware_gateway/sensor_config.h"
#include "libs/common/mutex.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

using Steady = std::chrono::steady_clock;

struct HokuyoOptions {
  StreamEndpoint endpoint;
  bool intensity = false;
  double scan_speed = 0.35;  // rad/s of tilt.
  double timeout_s = 1.0;
  double reconnect_max_s = 5.0;
  int sync_exchanges = 10;
  SweepWindow default_window;
};

struct TimedScan {
  int64_t stamp_ns = 0;  // host (rig clock).
  std::vector<Eigen::Vector3f> p_SP_S;
};

class HokuyoScip2 final : public RangeSensor {
 public:
  HokuyoScip2(std::string id, std::string frame_id, int link, HokuyoOptions options,
              RigContext& context)
      : id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        link_(link),
        options_(std::move(options)),
        model_(context.model),
        clock_(context.clock),
        joints_(context.joints),
        gate_(context.gate),
        pan_tilt_(context.pan_tilt) {
    reader_ = std::thread([this] { ReaderLoop(); });
    // The field of view is the sensor's own when it answers in time; else a UTM-30LX's.
    MutexLock lock(&mutex_);
    const auto identified = [this]()
                                ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return info_.has_value(); };
    mutex_.AwaitWithTimeout(identified, SteadySeconds(options_.timeout_s + 0.5));
    const scip2::SensorInfo info = info_.value_or(DefaultInfo());
    view_ = {.axes = geometry::FieldOfView::Axes::kForwardX,
             .horizontal_min_rad = info.StepAngle(info.first_step),
             .horizontal_max_rad = info.StepAngle(info.last_step),
             .vertical_min_rad = -0.125 * M_PI / 180,
             .vertical_max_rad = 0.125 * M_PI / 180,
             .min_range_m = info.min_range_mm * 1e-3,
             .max_range_m = info.max_range_mm * 1e-3};
  }

  ~HokuyoScip2() override {
    stop_ = true;
    reader_.join();
  }

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  geometry::SensorKind kind() const override { return geometry::SensorKind::kSwept2d; }
  const geometry::FieldOfView& view() const override { return view_; }
  SweepWindow DefaultWindow() const override { return options_.default_window; }
  DeviceHealth Health() const override { return health_.Snapshot(); }

  absl::StatusOr<double> Sweep(const SweepWindow& window,
                               const std::function<bool(ScanLine)>& on_line) override {
    std::unique_lock busy(sweeping_, std::try_to_lock);
    if (!busy.owns_lock())
      return absl::AbortedError(absl::StrCat("a scan of '", id_, "' is already running"));
    if (absl::Status s = gate_->CheckMotionAllowed(); !s.ok()) return s;
    double scan_period = 0.025;
    uint64_t generation = 0;
    {
      MutexLock lock(&mutex_);
      const auto streaming_or_fault = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
        return streaming_ || !sensor_fault_.empty();
      };
      mutex_.AwaitWithTimeout(streaming_or_fault, SteadySeconds(options_.timeout_s));
      if (!sensor_fault_.empty())
        return absl::UnavailableError(absl::StrCat(Name(), " reports ", sensor_fault_));
      if (!streaming_) {
        if (absl::Status dropping = Dropping(); !dropping.ok()) return dropping;
        return absl::UnavailableError(absl::StrCat(
            Name(), " is not streaming: ", last_error_.empty() ? "no scan yet" : last_error_));
      }
      scan_period = info_->scan_period_s();
      generation = generation_;
    }
    absl::StatusOr<double> approach = pan_tilt_->MoveTo(window.pan, window.tilt_min);
    if (!approach.ok()) return approach.status();
    const int64_t start_ns = clock_->NowNs();
    absl::Status failure;
    int delivered = 0;
    const auto deliver_until = [&](int64_t until_ns) {
      for (TimedScan& scan : Take(start_ns, until_ns)) {
        if (!failure.ok()) return false;
        ++delivered;
        absl::StatusOr<JointSnapshot> joints = joints_->At(scan.stamp_ns);
        if (!joints.ok()) continue;  // older than the history: cannot be posed.
        ScanLine line;
        line.stamp_ns = scan.stamp_ns;
        line.X_WS = model_->CalcLinkPose(link_, joints->positions);
        line.p_SP_S = std::move(scan.p_SP_S);
        line.joints = *std::move(joints);
        if (!on_line(std::move(line))) {
          failure = absl::CancelledError(absl::StrCat("the scan of '", id_, "' was cancelled"));
          return false;
        }
      }
      return true;
    };
    const PanTiltTick tick = [&](const PanTiltState&, int64_t now_ns) {
      failure = Check(generation);
      return failure.ok() && deliver_until(now_ns);
    };
    absl::StatusOr<double> sweep =
        pan_tilt_->MoveTo(window.pan, window.tilt_max, options_.scan_speed, scan_period, tick);
    if (!failure.ok()) return failure;
    if (!sweep.ok()) return sweep.status();
    // The scans taken up to the motion's end arrive a little after it.
    const int64_t end_ns = clock_->NowNs();
    const Steady::time_point give_up = Steady::now() + SteadySeconds(options_.timeout_s);
    for (;;) {
      if (!deliver_until(end_ns)) return failure;
      {
        MutexLock lock(&mutex_);
        if (newest_stamp_ns_ >= end_ns) break;
        const auto arrived_or_lost = [this, end_ns,
                                      generation]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
          return newest_stamp_ns_ >= end_ns || generation_ != generation;
        };
        mutex_.AwaitWithTimeout(arrived_or_lost,
                                std::max(give_up - Steady::now(), Steady::duration::zero()));
      }
      if (absl::Status s = Check(generation); !s.ok()) return s;
      if (Steady::now() >= give_up) break;
    }
    if (!deliver_until(end_ns)) return failure;
    if (delivered == 0) {
      // Nothing valid came in the whole sweep: say why, rather than hand on an empty scan.
      if (absl::Status dropping = Dropping(); !dropping.ok()) return dropping;
      return absl::UnavailableError(absl::StrCat(Name(), " delivered no scan during the sweep"));
    }
    return *approach + *sweep;
  }

 private:
  static scip2::SensorInfo DefaultInfo() {
    scip2::SensorInfo info;
    info.min_range_mm = 23, info.max_range_mm = 30000, info.steps_per_turn = 1440;
    info.first_step = 0, info.last_step = 1080, info.front_step = 540, info.motor_rpm = 2400;
    return info;
  }

  std::string Name() const {
    return absl::StrCat("lidar '", id_, "' (hokuyo_scip2, ", options_.endpoint.ToString(), ")");
  }

  /// OK while the connection this sweep began on streams.
  absl::Status Check(uint64_t generation) {
    MutexLock lock(&mutex_);
    if (generation_ != generation) {
      return absl::UnavailableError(
          absl::StrCat(Name(), " lost its connection mid-sweep: ", last_error_));
    }
    if (!sensor_fault_.empty())
      return absl::UnavailableError(absl::StrCat(Name(), " reports ", sensor_fault_));
    const double silent = (clock_->NowNs() - last_arrival_ns_) * 1e-9;
    if (silent > options_.timeout_s) {
      if (absl::Status dropping = Dropping(); !dropping.ok()) return dropping;
      return absl::DeadlineExceededError(absl::StrFormat(
          "%s sent no scan for %.2f s (timeout_s %.2f)", Name(), silent, options_.timeout_s));
    }
    return absl::OkStatus();
  }

  /// UNAVAILABLE naming the share and the cause when the sensor sends scans but drops most (and
  /// dropped one within timeout_s: a sensor gone silent is not said to be sending).
  absl::Status Dropping() const {
    const DropCount drops = health_.Drops();
    const double since_s = (clock_->NowNs() - drops.last_ns) * 1e-9;
    if (drops.dropped == 0 || drops.share() < 0.5 || since_s > options_.timeout_s) {
      return absl::OkStatus();
    }
    return absl::UnavailableError(absl::StrCat(Name(), " sends scans but ", drops.dropped,
                                               " of its last ", drops.items, " were dropped (",
                                               drops.last_error, ")"));
  }

  /// The queued scans stamped in [from, until]; older ones are dropped.
  std::vector<TimedScan> Take(int64_t from_ns, int64_t until_ns) {
    MutexLock lock(&mutex_);
    std::vector<TimedScan> out;
    while (!queue_.empty() && queue_.front().stamp_ns <= until_ns) {
      if (queue_.front().stamp_ns >= from_ns) out.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    return out;
  }

  // --- the reader thread ---

  void ReaderLoop() {
    Backoff backoff(0.05, options_.reconnect_max_s);
    while (!stop_) {
      bool streamed = false;
      absl::Status s = Session(&streamed);
      if (stop_) break;
      {
        MutexLock lock(&mutex_);
        if (streaming_) ++generation_;
        streaming_ = false;
        last_error_ = std::string(s.message());
        sensor_fault_.clear();
      }
      health_.SetState(DeviceHealth::State::kDown, std::string(s.message()));
      // A silent sensor (at any point) is a timeout; a session that streamed and then failed,
      // a disconnect; one that never got to stream, a failed connection attempt.
      const bool timeout = s.code() == absl::StatusCode::kDeadlineExceeded;
      health_.Error(std::string(s.message()), clock_->NowNs(),
                    timeout    ? "timeouts"
                    : streamed ? "disconnects"
                               : "connect_failures");
      if (streamed) backoff.Reset();  // it was up: retry soon.
      SleepUnlessStopped(backoff.Next(), stop_);
    }
  }

  /// Reads one reply with the stop flag checked every 100 ms; DEADLINE_EXCEEDED after `timeout`.
  absl::StatusOr<scip2::Reply> Read(ByteStream& stream, double timeout, bool parameters = false) {
    const Steady::time_point give_up = Steady::now() + SteadySeconds(timeout);
    std::vector<std::string> lines;
    for (;;) {
      if (stop_) return absl::CancelledError("stopping");
      const Steady::time_point deadline =
          std::min(give_up, Steady::now() + std::chrono::milliseconds(100));
      absl::StatusOr<std::string> line = stream.ReadLine(deadline);
      if (!line.ok()) {
        if (line.status().code() == absl::StatusCode::kDeadlineExceeded && Steady::now() < give_up)
          continue;
        if (line.status().code() == absl::StatusCode::kDeadlineExceeded)
          return absl::DeadlineExceededError(absl::StrFormat("no reply for %.2f s", timeout));
        return line.status();
      }
      while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
      if (line->empty()) {
        if (lines.empty()) continue;
        return scip2::ParseReply(lines, parameters);
      }
      lines.push_back(*std::move(line));
      if (lines.size() > 2048) return absl::InvalidArgumentError("a reply of more than 2048 lines");
    }
  }

  /// A command and its reply; a status other than 00 (or `also_ok`) is an error naming it.
  absl::StatusOr<scip2::Reply> Command(ByteStream& stream, const std::string& command,
                                       bool parameters = false, const char* also_ok = "00") {
    if (absl::Status s = stream.Write(command + "\n"); !s.ok()) return s;
    for (int skipped = 0; skipped < 64; ++skipped) {
      absl::StatusOr<scip2::Reply> reply = Read(stream, options_.timeout_s, parameters);
      if (!reply.ok()) return reply.status();
      if (reply->echo.rfind(command.substr(0, 2), 0) != 0) continue;  // a late scan or reply.
      if (reply->status != "00" && reply->status != also_ok) {
        return absl::FailedPreconditionError(
            absl::StrCat("the sensor refused ", command, ": status ", reply->status, " (",
                         scip2::StatusMeaning(command.substr(0, 2), reply->status), ")"));
      }
      return reply;
    }
    return absl::InvalidArgumentError(absl::StrCat("no reply to ", command, " among 64"));
  }

  absl::Status Session(bool* connected) {
    absl::StatusOr<std::unique_ptr<ByteStream>> opened = OpenStream(
        options_.endpoint, std::chrono::milliseconds(static_cast<int>(options_.timeout_s * 1000)));
    if (!opened.ok()) return opened.status();
    ByteStream& stream = **opened;
    // Switch a SCIP 1.1 sensor to 2.0 (a 2.0 sensor may answer it with an error: ignored), and
    // stop a measurement a previous session left running.
    (void)stream.Write("SCIP2.0\n");
    (void)stream.Write("QT\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stream.DiscardInput();
    absl::StatusOr<scip2::Reply> vv = Command(stream, "VV", true);
    if (!vv.ok()) return Prefix(vv.status(), "identifying (VV)");
    absl::StatusOr<scip2::Reply> pp = Command(stream, "PP", true);
    if (!pp.ok()) return Prefix(pp.status(), "reading its parameters (PP)");
    absl::StatusOr<scip2::SensorInfo> info = scip2::ParseSensorInfo(vv->data, pp->data);
    if (!info.ok()) return info.status();
    (void)Command(stream, "II", true);  // the sensor's state; older models may refuse it.
    SensorClock clock;
    Synchronise(stream, clock);
    if (absl::StatusOr<scip2::Reply> bm = Command(stream, "BM", false, "02"); !bm.ok())
      return Prefix(bm.status(), "switching the laser on (BM)");
    const std::string md =
        scip2::MeasureCommand(options_.intensity, info->first_step, info->last_step);
    if (absl::Status s = stream.Write(md); !s.ok()) return s;
    if (ever_streamed_) health_.Count("reconnects");
    const std::string model = info->model.empty() ? info->product : info->model;
    const std::string detail = absl::StrFormat(
        "%s (serial %s, %s) on %s; %d steps of %.3f deg, %.0f Hz", model, info->serial,
        info->firmware, options_.endpoint.ToString(), info->last_step - info->first_step + 1,
        360.0 / info->steps_per_turn, 1 / info->scan_period_s());
    health_.SetState(DeviceHealth::State::kOk, detail);
    {
      // After the health: whoever waits for the identification sees it connected.
      MutexLock lock(&mutex_);
      info_ = *info;
    }
    return Stream(stream, *info, clock, detail, connected);
  }

  static absl::Status Prefix(const absl::Status& s, const std::string& doing) {
    return absl::Status(s.code(), absl::StrCat(doing, ": ", s.message()));
  }

  /// TM0, TM1 exchanges, TM2; a sensor that refuses leaves the clock to the arrivals alone.
  void Synchronise(ByteStream& stream, SensorClock& clock) {
    if (!Command(stream, "TM0").ok()) return;
    for (int i = 0; i < options_.sync_exchanges; ++i) {
      const int64_t sent = clock_->NowNs();
      absl::StatusOr<scip2::Reply> tm = Command(stream, "TM1");
      const int64_t received = clock_->NowNs();
      if (!tm.ok() || tm->data.empty()) break;
      absl::StatusOr<uint32_t> raw = scip2::Decode(tm->data[0]);
      if (raw.ok()) clock.AddExchange(sent, received, *raw);
    }
    (void)Command(stream, "TM2");
  }

  absl::Status Stream(ByteStream& stream, const scip2::SensorInfo& info, SensorClock& clock,
                      const std::string& detail, bool* connected) {
    int garbage_in_a_row = 0;
    while (!stop_) {
      absl::StatusOr<scip2::Reply> reply = Read(stream, options_.timeout_s);
      const int64_t arrival = clock_->NowNs();
      if (!reply.ok()) {
        if (reply.status().code() == absl::StatusCode::kDataLoss) {
          health_.Dropped(std::string(reply.status().message()), arrival, "checksum_errors");
          continue;
        }
        if (reply.status().code() != absl::StatusCode::kInvalidArgument) return reply.status();
        health_.Dropped(std::string(reply.status().message()), arrival, "protocol_errors");
        if (++garbage_in_a_row >= 10)
          return absl::DataLossError("ten replies in a row were not SCIP");
        continue;
      }
      if (reply->echo.rfind("M", 0) != 0) continue;  // a reply to something else.
      if (reply->status == "00") continue;           // the request's acknowledgement.
      if (reply->status != "99") {
        const std::string what = absl::StrCat("status ", reply->status, " (",
                                              scip2::StatusMeaning("MD", reply->status), ")");
        health_.Error(what, arrival, "sensor_errors");
        health_.SetState(DeviceHealth::State::kDegraded, what);
        {
          MutexLock lock(&mutex_);
          sensor_fault_ = what;
        }
        continue;
      }
      absl::StatusOr<scip2::ScanData> scan = scip2::DecodeScan(*reply);
      if (!scan.ok()) {
        health_.Dropped(std::string(scan.status().message()), arrival, "protocol_errors");
        if (++garbage_in_a_row >= 10)
          return absl::DataLossError("ten scans in a row did not decode");
        continue;
      }
      garbage_in_a_row = 0;
      *connected = true;
      ever_streamed_ = true;
      TimedScan timed;
      timed.stamp_ns = clock.AddArrival(scan->stamp_ms, arrival);
      timed.p_SP_S.reserve(scan->ranges_mm.size());
      for (size_t i = 0; i < scan->ranges_mm.size(); ++i) {
        const uint32_t r = scan->ranges_mm[i];
        if (r < static_cast<uint32_t>(std::max(info.min_range_mm, 20)) ||
            r > static_cast<uint32_t>(info.max_range_mm)) {
          continue;  // below DMIN: an error code, not a distance.
        }
        const double a = info.StepAngle(scan->first_step + static_cast<double>(i));
        const double m = r * 1e-3;
        timed.p_SP_S.emplace_back(static_cast<float>(m * std::cos(a)),
                                  static_cast<float>(m * std::sin(a)), 0.0f);
      }
      health_.Tick(timed.stamp_ns);  // the sensor's own cadence, not the arrivals' jitter.
      health_.Count("scans");
      {
        MutexLock lock(&mutex_);
        if (!sensor_fault_.empty()) health_.SetState(DeviceHealth::State::kOk, detail);
        sensor_fault_.clear();
        streaming_ = true;
        last_arrival_ns_ = arrival;
        newest_stamp_ns_ = std::max(newest_stamp_ns_, timed.stamp_ns);
        queue_.push_back(std::move(timed));
        while (queue_.size() > 400) queue_.pop_front();  // 10 s at 40 Hz.
      }
    }
    (void)stream.Write("QT\n");
    return absl::CancelledError("stopping");
  }

  const std::string id_, frame_id_;
  const int link_;
  const HokuyoOptions options_;
  const robot_model::RobotModel* model_;
  DeviceClock* clock_;
  JointStateStore* joints_;
  MotionGate* gate_;
  PanTilt* pan_tilt_;
  geometry::FieldOfView view_;
  HealthRecorder health_;
  std::mutex sweeping_;  // guards no data: one scan at a time (try_lock refuses a second).

  // Shared with the reader thread; waiters Await conditions on it (no condition variables).
  Mutex mutex_;
  std::optional<scip2::SensorInfo> info_ ABSL_GUARDED_BY(mutex_);
  bool streaming_ ABSL_GUARDED_BY(mutex_) = false;
  uint64_t generation_ ABSL_GUARDED_BY(mutex_) = 0;  // +1 at every lost connection.
  std::string last_error_ ABSL_GUARDED_BY(mutex_);
  std::string sensor_fault_ ABSL_GUARDED_BY(mutex_);
  int64_t last_arrival_ns_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t newest_stamp_ns_ ABSL_GUARDED_BY(mutex_) = 0;
  std::deque<TimedScan> queue_ ABSL_GUARDED_BY(mutex_);

  bool ever_streamed_ = false;  // the reader thread's own.
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

absl::StatusOr<std::unique_ptr<RangeSensor>> MakeHokuyo(const config::ConfigNode& node,
                                                        RigContext& context) {
  std::vector<std::string> keys = {"id",
                                   "driver",
                                   "frame_id",
                                   "kind",
                                   "intensity",
                                   "scan_speed",
                                   "timeout_s",
                                   "reconnect_max_s",
                                   "sync_exchanges",
                                   "default_tilt_center",
                                   "default_tilt_range",
                                   "default_pan"};
  keys.insert(keys.end(), kEndpointKeys.begin(), kEndpointKeys.end());
  if (absl::Status s = node.CheckKeys(keys); !s.ok()) return s;
  if (context.pan_tilt == nullptr)
    return node.Error("",
                      "a hokuyo_scip2 lidar is swept by a pan-tilt unit: configure pan_tilt too");
  if (context.clock->time_scale() != 1.0)
    return node.Error("driver",
                      "real devices run in real time: set hardware_gateway.time_scale to 1");
  absl::StatusOr<SensorMount> mount = ReadSensorMount(node, "lidar", geometry::SensorKind::kSwept2d,
                                                      {geometry::SensorKind::kSwept2d}, context);
  if (!mount.ok()) return mount.status();
  HokuyoOptions o;
  absl::StatusOr<StreamEndpoint> endpoint = ReadEndpoint(node, 10940, 115200);
  if (!endpoint.ok()) return endpoint.status();
  o.endpoint = *endpoint;
  double center = 0.45, range = 0.7, pan = 0, exchanges = 10;
  if (absl::Status s = node.ReadInRange({{"scan_speed", &o.scan_speed, 0.01, 10},
                                         {"timeout_s", &o.timeout_s, 0.05, 60},
                                         {"reconnect_max_s", &o.reconnect_max_s, 0.1, 600},
                                         {"sync_exchanges", &exchanges, 0, 100},
                                         {"default_tilt_center", &center, -M_PI, M_PI},
                                         {"default_tilt_range", &range, 0.01, 2 * M_PI},
                                         {"default_pan", &pan, -2 * M_PI, 2 * M_PI}});
      !s.ok()) {
    return s;
  }
  o.sync_exchanges = static_cast<int>(exchanges);
  absl::StatusOr<std::string> intensity = node.String("intensity", "false");
  if (!intensity.ok()) return intensity.status();
  if (*intensity != "true" && *intensity != "false")
    return node.Error("intensity", "must be true or false");
  o.intensity = *intensity == "true";
  o.default_window = {pan, center - range / 2, center + range / 2};
  return std::make_unique<HokuyoScip2>(mount->id, mount->frame_id, mount->link, o, context);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(RangeSensor, "hokuyo_scip2", MakeHokuyo);

}  // namespace designate::hardware
