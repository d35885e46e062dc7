#pragma once

// What designate-ocu's window is doing, as a plain state machine: operator input (clicks, keys)
// in, commands out; designation progress in, what to draw out. No gRPC and no window here, so it
// is tested without either (tests/client/ocu_session_test.cc).
//
//   LIVE --click--> PLANNING --DONE--> PLANNED --e--> EXECUTING --DONE--> LIVE
//                      |                  |              |
//                      +--error--> FAILED +--c--> LIVE   +--error--> FAILED --click/c--> ...
//
// A plan is always made first; `e` executes the plan on screen (the same camera, pixel and frame
// stamp, now with execute = true). An object out of the arm's reach gets a suggested approach
// (FAILED with the suggestion on screen); `a` accepts it: the same click, executed with the base
// allowed to drive there; where the robot would stand is drawn on the clicked frame. The live
// video is shaded with what the arm can reach (`h` toggles it). Space is STOP in every state and
// is never refused.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "designate/v1/orchestrator.pb.h"

namespace designate::ocu {

enum class Mode { kLive, kPlanning, kPlanned, kExecuting, kFailed };
const char* ModeName(Mode mode);

enum class Command {
  kNone,
  kDesignate,
  kCancel,
  kStop,
  kResume,
  kSnapshot,
  kNextCamera,
  kNextRobot,
  kQuit
};

/// The frame the operator clicked on, kept while its designation is on screen.
struct ClickedFrame {
  v1::Frame frame;
  v1::Pixel pixel;
};

/// One stage's progress: how far the stream got.
struct StageProgress {
  v1::Stage stage;
  enum class State { kPending, kRunning, kDone, kFailed } state = State::kPending;
};

class OcuSession {
 public:
  /// A click at image pixel (u, v) of `shown` (the frame on screen). Starts a plan (kDesignate)
  /// unless a designation is running or the click is outside the frame.
  Command OnClick(const v1::Frame& shown, double u, double v);
  /// A key code from cv::waitKey (the low byte).
  Command OnKey(int key);

  /// The request to send for kDesignate: plan-only for a click, execute for `e`.
  const v1::DesignateRequest& request() const { return request_; }

  void OnEvent(const v1::DesignateEvent& event);
  void OnFinished(const absl::Status& status);
  void OnStopped(const absl::Status& status);
  void OnResumed(const absl::Status& status);

  Mode mode() const { return mode_; }
  bool running() const { return mode_ == Mode::kPlanning || mode_ == Mode::kExecuting; }
  const std::optional<ClickedFrame>& clicked() const { return clicked_; }
  /// The approach the last designation suggested and did not drive (`a` accepts it).
  const std::optional<v1::Approach>& suggested_approach() const { return suggested_; }
  /// The result so far that came with the suggestion (the clicked camera's pose, the POIs):
  /// what the window draws where the robot would stand with.
  const std::optional<v1::DesignateResult>& suggestion() const { return suggestion_; }
  /// Whether the live video is shaded with what the arm can reach (`h` toggles; on at start).
  bool shade_reach() const { return shade_reach_; }
  /// The last DONE result (plan or execution), if the clicked frame's designation got that far.
  const std::optional<v1::DesignateResult>& result() const { return result_; }
  const std::vector<StageProgress>& stages() const { return stages_; }
  /// The latest progress and outcome lines, oldest first (at most kLogLimit).
  const std::vector<std::string>& log() const { return log_; }
  /// How many lines were ever logged (log() holds the last of them).
  size_t log_total() const { return log_total_; }
  /// One line for the banner: the mode and what the operator can do now.
  std::string Headline() const;
  bool stopped() const { return stopped_; }
  /// The devices' health (GetDiagnostics): those down or degraded become device_warning().
  void OnDiagnostics(const v1::GetDiagnosticsResponse& diagnostics);
  /// "DEVICE lidar down (hokuyo_scip2: why); ...", shown under the banner; "" when all are ok.
  const std::string& device_warning() const { return device_warning_; }

  /// What WatchDesignations says: the robot's activity, and other clients' designations (logged
  /// as "[client] STAGE: message"; the latest one's result drawn on the live video). The
  /// designation this session started itself is recognised by its request and left out.
  void OnWatched(const v1::WatchEvent& event);
  /// "arm held by ocu-2, moving; watching ocu-2's designation at PLAN", or "" with nothing to say.
  std::string WatchLine() const;
  /// Another client's latest designation that ended DONE, and the camera it was made on.
  const std::optional<v1::DesignateResult>& observed_result() const { return observed_result_; }
  const std::string& observed_camera() const { return observed_camera_; }

  /// True while the watch says the arm or the base moves (a reach view is then stale).
  bool robot_moving() const {
    return activity_.has_value() && (activity_->arm_moving() || activity_->base_moving());
  }
  /// Every robot of the fleet in one line ("alpha: arm free | bravo: DOWN ..."), drawn as a band;
  /// "" without a fleet.
  void set_fleet_line(std::string line) { fleet_line_ = std::move(line); }
  const std::string& fleet_line() const { return fleet_line_; }
  /// The camera a request without camera_id designates from (the robot's first).
  void set_default_camera(std::string id) { default_camera_ = std::move(id); }
  void set_client_id(std::string id) { client_id_ = std::move(id); }
  void set_standoff_m(double standoff_m) { standoff_m_ = standoff_m; }

  static constexpr size_t kLogLimit = 256;

 private:
  void StartStages();
  void Log(std::string line);
  Command Designate(bool execute, bool allow_base_motion = false);

  Mode mode_ = Mode::kLive;
  std::optional<ClickedFrame> clicked_;
  std::optional<v1::DesignateResult> result_;
  std::optional<v1::Approach> suggested_;
  std::optional<v1::DesignateResult> suggestion_;
  // Observed (WatchDesignations): the activity, and other clients' designations.
  bool Mine(const v1::DesignateRequest& request) const;
  std::optional<v1::Activity> activity_;
  std::set<std::string> mine_;  // designation ids of this session's own requests.
  std::string observed_id_, observed_client_;
  v1::Stage observed_stage_ = v1::STAGE_UNSPECIFIED;
  bool observed_running_ = false;
  std::optional<v1::DesignateResult> observed_result_;
  std::string observed_camera_;
  std::string default_camera_;
  std::string fleet_line_;
  bool shade_reach_ = true;
  v1::DesignateRequest request_;
  std::vector<StageProgress> stages_;
  std::vector<std::string> log_;
  std::string client_id_ = "designate-ocu";
  double standoff_m_ = 0.0;
  size_t log_total_ = 0;
  bool stopped_ = false;
  std::string device_warning_;
};

}  // namespace designate::ocu
