#include "client/ocu/session.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace designate::ocu {

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kLive:
      return "LIVE";
    case Mode::kPlanning:
      return "PLANNING";
    case Mode::kPlanned:
      return "PLANNED";
    case Mode::kExecuting:
      return "EXECUTING";
    case Mode::kFailed:
      return "FAILED";
  }
  return "?";
}

Command OcuSession::OnClick(const v1::Frame& shown, double u, double v) {
  if (running()) {
    Log("busy: a designation is running (c cancels it, space stops all motion)");
    return Command::kNone;
  }
  if (!std::isfinite(u) || !std::isfinite(v) || u < 0 || v < 0 || u >= shown.width() ||
      v >= shown.height() || shown.jpeg().empty()) {
    return Command::kNone;
  }
  clicked_ = ClickedFrame{shown, {}};
  clicked_->pixel.set_u(u);
  clicked_->pixel.set_v(v);
  result_.reset();
  return Designate(false);
}

Command OcuSession::Designate(bool execute, bool allow_base_motion) {
  suggested_.reset();
  suggestion_.reset();
  request_.Clear();
  request_.set_camera_id(clicked_->frame.camera_id());
  *request_.mutable_pixel() = clicked_->pixel;
  request_.set_frame_stamp_ns(clicked_->frame.stamp_ns());
  request_.set_execute(execute);
  request_.set_allow_base_motion(allow_base_motion);
  request_.set_standoff_m(standoff_m_);
  request_.set_client_id(client_id_);
  mode_ = execute ? Mode::kExecuting : Mode::kPlanning;
  StartStages();
  Log(absl::StrFormat("%s pixel (%.0f, %.0f) of %s",
                      allow_base_motion ? "drive and execute"
                      : execute         ? "execute"
                                        : "plan",
                      clicked_->pixel.u(), clicked_->pixel.v(), clicked_->frame.camera_id()));
  return Command::kDesignate;
}

Command OcuSession::OnKey(int key) {
  switch (key) {
    case ' ':
      return Command::kStop;
    case 'q':
      return Command::kQuit;
    case 'r':
      return Command::kResume;
    case 'p':
      return Command::kSnapshot;
    case 'e':
    case '\r':
    case '\n':
      if (mode_ == Mode::kPlanned && result_.has_value()) return Designate(true);
      Log(mode_ == Mode::kPlanned ? "nothing to execute"
                                  : "execute needs a plan on screen: click an object first");
      return Command::kNone;
    case 'a':
      if (!running() && suggested_.has_value() && clicked_.has_value())
        return Designate(true, true);
      Log("no approach to accept: an object out of reach gets one suggested");
      return Command::kNone;
    case 'c':
    case 27:  // Esc
      if (running()) return Command::kCancel;
      suggested_.reset();
      suggestion_.reset();
      mode_ = Mode::kLive;
      clicked_.reset();
      result_.reset();
      stages_.clear();
      return Command::kNone;
    case 'h':
      shade_reach_ = !shade_reach_;
      Log(shade_reach_ ? "reach shading on: green the arm reaches now, blue after an approach"
                       : "reach shading off (h turns it on)");
      return Command::kNone;
    case 'm':
      if (running()) {
        Log("busy: finish or cancel the designation before switching robots");
        return Command::kNone;
      }
      return Command::kNextRobot;
    case 'n':
      if (running()) {
        Log("busy: finish or cancel the designation before switching cameras");
        return Command::kNone;
      }
      return Command::kNextCamera;
    default:
      return Command::kNone;
  }
}

void OcuSession::StartStages() {
  stages_.clear();
  for (v1::Stage s :
       {v1::RAY, v1::ESTIMATE, v1::AIM, v1::SCAN, v1::REFINE, v1::GOAL, v1::IK, v1::PLAN}) {
    stages_.push_back({s});
  }
  if (request_.execute()) stages_.push_back({v1::MOVE});
  stages_.push_back({v1::DONE});
  stages_.front().state = StageProgress::State::kRunning;
}

void OcuSession::OnEvent(const v1::DesignateEvent& event) {
  Log(absl::StrCat(v1::Stage_Name(event.stage()), ": ", event.message()));
  if (event.has_approach() && !event.approach().driven()) {
    suggested_ = event.approach();
    if (event.has_result()) {
      suggestion_ = event.result();
      *suggestion_->mutable_approach() = event.approach();  // the one the event suggests.
    }
  }
  // APPROACH runs only when the arm cannot reach from here: its box appears after PLAN then.
  const auto known = [&](v1::Stage stage) {
    return std::any_of(stages_.begin(), stages_.end(),
                       [&](const StageProgress& p) { return p.stage == stage; });
  };
  if (event.stage() == v1::APPROACH && !known(v1::APPROACH)) {
    auto at = std::find_if(stages_.begin(), stages_.end(),
                           [](const StageProgress& p) { return p.stage == v1::PLAN; });
    for (auto it = stages_.begin(); it != stages_.end() && it <= at; ++it)
      it->state = StageProgress::State::kDone;
    stages_.insert(at == stages_.end() ? at : at + 1, {v1::APPROACH});
  }
  // Stages up to the event's are done (a skipped sweep still reports SCAN); the next one runs.
  bool reached = false;
  for (StageProgress& s : stages_) {
    if (reached) {
      s.state = StageProgress::State::kRunning;
      break;
    }
    s.state = StageProgress::State::kDone;
    reached = s.stage == event.stage();
  }
  if (event.stage() == v1::DONE) result_ = event.result();
}

void OcuSession::OnFinished(const absl::Status& status) {
  for (StageProgress& s : stages_) {
    if (s.state == StageProgress::State::kRunning)
      s.state = status.ok() ? StageProgress::State::kDone : StageProgress::State::kFailed;
  }
  if (!status.ok()) {
    mode_ = Mode::kFailed;
    Log(absl::StrCat("failed: ", absl::StatusCodeToString(status.code()), ": ", status.message()));
    return;
  }
  if (!result_.has_value()) {
    mode_ = Mode::kFailed;
    Log("failed: the designation ended without a result");
    return;
  }
  const bool executed = result_->executed();
  Log(absl::StrCat(executed ? "executed " : "planned ", result_->designation_id(),
                   executed ? "" : ": e executes it, c clears"));
  mode_ = executed ? Mode::kLive : Mode::kPlanned;
}

void OcuSession::OnStopped(const absl::Status& status) {
  if (status.ok()) {
    stopped_ = true;
    Log("STOPPED: all motion halted; r resumes");
  } else {
    Log(absl::StrCat("STOP FAILED: ", absl::StatusCodeToString(status.code()), ": ",
                     status.message()));
  }
}

void OcuSession::OnResumed(const absl::Status& status) {
  if (status.ok()) {
    stopped_ = false;
    Log("motion allowed again");
  } else {
    Log(absl::StrCat("resume failed: ", absl::StatusCodeToString(status.code()), ": ",
                     status.message()));
  }
}

bool OcuSession::Mine(const v1::DesignateRequest& request) const {
  return request.camera_id() == request_.camera_id() &&
         request.frame_stamp_ns() == request_.frame_stamp_ns() &&
         request.pixel().u() == request_.pixel().u() &&
         request.pixel().v() == request_.pixel().v() && request.execute() == request_.execute();
}

void OcuSession::OnWatched(const v1::WatchEvent& event) {
  if (event.has_activity()) {
    activity_ = event.activity();
    return;
  }
  const std::string& id = event.designation_id();
  if (event.has_started()) {
    // Ours while it runs (the orchestrator logs it under the client it knows us by).
    if (running() && Mine(event.started())) {
      mine_.insert(id);
      return;
    }
    if (mine_.count(id) != 0) return;
    observed_id_ = id;
    observed_client_ = event.client_id();
    observed_stage_ = v1::STAGE_UNSPECIFIED;
    observed_running_ = true;
    observed_result_.reset();
    observed_camera_ =
        event.started().camera_id().empty() ? default_camera_ : event.started().camera_id();
    Log(absl::StrCat("[", event.client_id(), "] started ",
                     event.started().execute() ? "execute" : "plan", " on ", observed_camera_));
    return;
  }
  if (mine_.count(id) != 0 || id != observed_id_) return;
  if (event.has_event()) {
    observed_stage_ = event.event().stage();
    if (event.event().stage() != v1::MOVE || event.event().message().ends_with(" 0%")) {
      Log(absl::StrCat("[", observed_client_, "] ", v1::Stage_Name(observed_stage_), ": ",
                       event.event().message()));
    }
    if (event.event().stage() == v1::DONE) observed_result_ = event.event().result();
  } else if (event.has_finished()) {
    observed_running_ = false;
    Log(absl::StrCat("[", observed_client_, "] finished ", event.finished().outcome(),
                     event.finished().message().empty() ? "" : ": ", event.finished().message()));
  }
}

std::string OcuSession::WatchLine() const {
  std::string line;
  if (activity_.has_value()) {
    const std::string& holder = activity_->controlling_client();
    if (!holder.empty()) line = absl::StrCat("arm held by ", holder);
    if (activity_->arm_moving() || activity_->base_moving())
      absl::StrAppend(&line, line.empty() ? "" : ", ", "robot moving");
  }
  if (observed_running_) {
    absl::StrAppend(&line, line.empty() ? "" : "; ", "watching ", observed_client_,
                    "'s designation at ", v1::Stage_Name(observed_stage_));
  }
  return line;
}

void OcuSession::OnDiagnostics(const v1::GetDiagnosticsResponse& diagnostics) {
  std::string down;
  for (const v1::DeviceDiagnostics& d : diagnostics.devices()) {
    if (d.state() != v1::DeviceDiagnostics::DOWN && d.state() != v1::DeviceDiagnostics::DEGRADED)
      continue;
    absl::StrAppend(&down, down.empty() ? "" : "; ", d.id(), " ",
                    d.state() == v1::DeviceDiagnostics::DOWN ? "down" : "degraded", " (",
                    d.driver(), ": ", d.detail().substr(0, 80), ")");
  }
  device_warning_ = down.empty() ? "" : absl::StrCat("DEVICE ", down);
}

std::string OcuSession::Headline() const {
  std::string what;
  switch (mode_) {
    case Mode::kLive:
      what = "click an object to plan a move to it";
      break;
    case Mode::kPlanning:
      what = "planning... (c cancels)";
      break;
    case Mode::kPlanned:
      what = "plan on screen: e executes, c clears, click plans again";
      break;
    case Mode::kExecuting:
      what = "arm moving (space STOPS, c cancels)";
      break;
    case Mode::kFailed:
      what = suggested_.has_value()
                 ? absl::StrFormat(
                       "out of reach: a drives %.2f m forward, %.2f m left, turns %.0f deg "
                       "(%.1f s) and reaches it; c clears",
                       suggested_->forward_m(), suggested_->left_m(),
                       suggested_->heading_rad() * 180 / M_PI, suggested_->drive_time_s())
                 : "failed (see below): click to try again, c clears";
      break;
  }
  return absl::StrCat(stopped_ ? "[STOPPED] " : "", ModeName(mode_), ": ", what);
}

void OcuSession::Log(std::string line) {
  log_.push_back(std::move(line));
  ++log_total_;
  if (log_.size() > kLogLimit) log_.erase(log_.begin());
}

}  // namespace designate::ocu
