// designate-ocu: an operator control unit in an OpenCV window. Live video from one of the robot's
// cameras; click an object to plan a move of the arm to it, see the plan drawn on the frame you
// clicked, press e to execute it and space to stop everything. Talks only to the orchestrator.
// Every progress line also goes to stdout, so a session leaves a record.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/channel.h"
#include "client/fleet.h"
#include "client/ocu/runner.h"
#include "client/ocu/session.h"
#include "client/ocu/view.h"
#include "libs/common/mutex.h"

namespace {

using namespace designate;  // NOLINT: a main.

struct Flags {
  std::string server = "127.0.0.1:50050";
  std::string camera;
  std::string client_id;
  std::string snapshot_dir = ".";
  double fps = 10.0;
  double scale = 1.0;
  double standoff_m = 0.0;
  double timeout_s = 10.0;
  std::string ca, cert, key;
  std::string fleet, robot;  // a fleet file, and the robot to start on (default: its first).
};

// One robot the window can control: its name in the fleet ("" without one) and its channel.
struct RobotLink {
  std::string name, server;
  std::shared_ptr<grpc::Channel> channel;
};

// What the window's loop ended with.
enum class Ended { kQuit, kNextRobot };

constexpr char kWindow[] = "designate-ocu";

// Clicks on the window, from OpenCV's mouse callback to the window loop.
class Clicks {
 public:
  void Add(cv::Point2d p_window) ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    points_.push_back(p_window);
  }
  std::vector<cv::Point2d> Take() ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    return std::exchange(points_, {});
  }

 private:
  Mutex mutex_;
  std::vector<cv::Point2d> points_ ABSL_GUARDED_BY(mutex_);  // window pixels.
};

void OnMouse(int event, int x, int y, int, void* data) {
  if (event != cv::EVENT_LBUTTONDOWN) return;
  auto* clicks = static_cast<Clicks*>(data);
  clicks->Add(cv::Point2d(x, y));
}

std::string DefaultClientId() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return absl::StrCat("designate-ocu@", host);
}

absl::StatusOr<std::vector<std::string>> Cameras(v1::Orchestrator::Stub& stub, double timeout_s) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(int64_t(timeout_s * 1000)));
  v1::ListCamerasResponse response;
  if (grpc::Status s = stub.ListCameras(&context, {}, &response); !s.ok()) return ocu::ToAbsl(s);
  std::vector<std::string> ids;
  for (const auto& c : response.cameras()) ids.push_back(c.id());
  if (ids.empty()) return absl::NotFoundError("the robot has no cameras");
  return ids;
}

// Prints the session's log lines that are new since the last call: the terminal (and a test) gets
// the record of what the window showed.
void Echo(const ocu::OcuSession& session, size_t* echoed) {
  const auto& log = session.log();
  const size_t first = session.log_total() - log.size();
  for (size_t i = std::max(*echoed, first); i < session.log_total(); ++i) {
    std::printf("ocu: %s\n", log[i - first].c_str());
  }
  std::fflush(stdout);
  *echoed = session.log_total();
}

// The robots the window can switch between: the fleet file's, or --server alone.
absl::StatusOr<std::vector<RobotLink>> Robots(const Flags& flags) {
  std::vector<client::FleetRobot> listed;
  if (flags.fleet.empty()) {
    listed.push_back(
        {"", {.server = flags.server, .ca = flags.ca, .cert = flags.cert, .key = flags.key}});
  } else {
    absl::StatusOr<std::vector<client::FleetRobot>> fleet = client::LoadFleet(flags.fleet);
    if (!fleet.ok()) return fleet.status();
    listed = *std::move(fleet);
  }
  std::vector<RobotLink> robots;
  for (const client::FleetRobot& r : listed) {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::MakeChannel(r.channel);
    if (!channel.ok()) return channel.status();
    robots.push_back({r.name, r.channel.server, *channel});
  }
  return robots;
}

class Ocu {
 public:
  Ocu(const Flags& flags, const RobotLink& robot, std::vector<std::string> cameras,
      const ocu::FleetWatch* fleet)
      : flags_(flags),
        robot_(robot),
        fleet_(fleet),
        stub_(v1::Orchestrator::NewStub(robot.channel)),
        cameras_(std::move(cameras)),
        runner_(stub_, 300.0) {
    session_.set_client_id(flags.client_id);
    session_.set_standoff_m(flags.standoff_m);
    session_.set_default_camera(cameras_.front());
    camera_index_ = 0;
    for (size_t i = 0; i < cameras_.size(); ++i) {
      if (cameras_[i] == flags.camera) camera_index_ = i;
    }
    feed_ = std::make_unique<ocu::FrameFeed>(stub_, cameras_[camera_index_], flags.fps);
    reach_.SetCamera(cameras_[camera_index_]);
  }

  // Until the operator quits, closes the window, or switches robots (m).
  Ended Run() {
    cv::setMouseCallback(kWindow, OnMouse, &clicks_);
    std::printf("ocu: connected to %s%s, camera %s (%zu cameras); click an object in the window\n",
                robot_.name.empty() ? "" : (robot_.name + " at ").c_str(), robot_.server.c_str(),
                feed_->camera_id().c_str(), cameras_.size());
    std::fflush(stdout);
    while (!next_robot_) {
      Refresh();
      for (const cv::Point2d& p : TakeClicks()) {
        if (shown_.has_value())
          Do(session_.OnClick(*shown_, p.x / flags_.scale, p.y / flags_.scale));
      }
      // Qt reports keys without text (arrows, F-keys) as 0x01xxxxxx: ignored, or their low byte
      // would read as a letter. Other backends may add modifier bits above the low byte.
      const int key = cv::waitKey(30);
      if (key >= 0 && key < 0x01000000 && Do(session_.OnKey(key & 0xFF))) break;
      if (cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) < 1)
        break;  // closed by the operator.
    }
    runner_.Cancel();
    return next_robot_ ? Ended::kNextRobot : Ended::kQuit;
  }

 private:
  std::vector<cv::Point2d> TakeClicks() { return clicks_.Take(); }

  // Applies queued designation progress and draws the window.
  void Refresh() {
    // Watched events first: this session's own designation is recognised while it still runs.
    for (const v1::WatchEvent& event : watch_.Drain()) session_.OnWatched(event);
    for (auto& update : runner_.Drain()) {
      if (auto* event = std::get_if<v1::DesignateEvent>(&update)) {
        session_.OnEvent(*event);
      } else {
        session_.OnFinished(std::get<absl::Status>(update));
      }
    }
    if (std::optional<v1::Frame> frame = feed_->Latest();
        frame.has_value() && frame->stamp_ns() != shown_stamp_) {
      shown_stamp_ = frame->stamp_ns();
      live_ = ocu::DecodeFrame(frame->jpeg());
      if (!shown_.has_value()) {
        std::printf("ocu: video from %s, %ux%u\n", frame->camera_id().c_str(), frame->width(),
                    frame->height());
      }
      shown_ = std::move(frame);
    }
    // The clicked frame is decoded once per click, not once per redraw.
    const v1::Frame* clicked = session_.clicked() ? &session_.clicked()->frame : nullptr;
    if (clicked != nullptr && clicked->stamp_ns() != clicked_stamp_) {
      clicked_stamp_ = clicked->stamp_ns();
      clicked_image_ = ocu::DecodeFrame(clicked->jpeg());
    }
    if (std::optional<v1::GetDiagnosticsResponse> d = devices_.Latest()) session_.OnDiagnostics(*d);
    // Shaded only on the live video, and not while the arm moves (the view is of one pose).
    if (fleet_ != nullptr) session_.set_fleet_line(fleet_->Line(robot_.name));
    reach_.SetEnabled(session_.shade_reach() && session_.mode() == ocu::Mode::kLive &&
                      !session_.robot_moving());
    const std::optional<v1::ReachView> reach = reach_.Latest();
    view_ = ocu::ComposeView(live_, clicked_image_, feed_->camera_id(), session_,
                             reach ? &*reach : nullptr);
    cv::Mat shown_view = view_;
    if (flags_.scale != 1.0)
      cv::resize(view_, shown_view, cv::Size(), flags_.scale, flags_.scale, cv::INTER_AREA);
    cv::imshow(kWindow, shown_view);
    Echo(session_, &echoed_);
  }

  // Carries out a command; true means quit.
  bool Do(ocu::Command command) {
    switch (command) {
      case ocu::Command::kNone:
        break;
      case ocu::Command::kDesignate:
        if (absl::Status s = runner_.Start(session_.request()); !s.ok()) session_.OnFinished(s);
        break;
      case ocu::Command::kCancel:
        runner_.Cancel();
        break;
      case ocu::Command::kStop:
        session_.OnStopped(CallStop());
        break;
      case ocu::Command::kResume:
        session_.OnResumed(CallResume());
        break;
      case ocu::Command::kSnapshot:
        Snapshot();
        break;
      case ocu::Command::kNextCamera:
        camera_index_ = (camera_index_ + 1) % cameras_.size();
        feed_ = std::make_unique<ocu::FrameFeed>(stub_, cameras_[camera_index_], flags_.fps);
        reach_.SetCamera(cameras_[camera_index_]);
        live_ = cv::Mat();
        shown_.reset();
        std::printf("ocu: camera %s\n", cameras_[camera_index_].c_str());
        break;
      case ocu::Command::kNextRobot:
        if (fleet_ == nullptr) {
          std::printf("ocu: no fleet: start with --fleet FILE to switch robots\n");
          break;
        }
        next_robot_ = true;
        break;
      case ocu::Command::kQuit:
        return true;
    }
    return false;
  }

  void Deadline(grpc::ClientContext* context) const {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(flags_.timeout_s * 1000)));
  }

  absl::Status CallStop() {
    grpc::ClientContext context;
    Deadline(&context);
    v1::StopRequest request;
    request.set_client_id(flags_.client_id);
    request.set_reason("designate-ocu: operator pressed STOP");
    v1::StopResponse response;
    return ocu::ToAbsl(stub_->Stop(&context, request, &response));
  }

  absl::Status CallResume() {
    grpc::ClientContext context;
    Deadline(&context);
    v1::OrchestratorResumeRequest request;
    request.set_client_id(flags_.client_id);
    v1::OrchestratorResumeResponse response;
    return ocu::ToAbsl(stub_->Resume(&context, request, &response));
  }

  void Snapshot() {
    const std::string path =
        (std::filesystem::path(flags_.snapshot_dir) / absl::StrCat("ocu-", ++snapshots_, ".png"))
            .string();
    const bool ok = cv::imwrite(path, view_);
    std::printf("ocu: %s %s\n", ok ? "saved view to" : "could not write", path.c_str());
    std::fflush(stdout);
  }

  const Flags flags_;
  const RobotLink robot_;
  const ocu::FleetWatch* fleet_;  // null without a fleet file.
  bool next_robot_ = false;
  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  const std::vector<std::string> cameras_;
  size_t camera_index_;
  std::unique_ptr<ocu::FrameFeed> feed_;
  ocu::DesignationRunner runner_;
  ocu::DeviceWatch devices_{stub_, 1.0};
  ocu::WatchFeed watch_{stub_};
  ocu::ReachWatch reach_{stub_, "", 2.0};  // the camera is set once camera_index_ is.
  ocu::OcuSession session_;
  Clicks clicks_;
  std::optional<v1::Frame> shown_;
  int64_t shown_stamp_ = -1;
  cv::Mat live_, view_;
  cv::Mat clicked_image_;       // session_.clicked()'s frame, decoded,
  int64_t clicked_stamp_ = -1;  // whose stamp this is.
  size_t echoed_ = 0;
  static inline int snapshots_ = 0;  // numbered across robots: one window, one series.
};

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  CLI::App app(
      "designate-ocu: live video from the robot; click an object to plan a move of the arm to it, "
      "e to execute the plan, SPACE to stop all motion, q to quit.\n"
      "Needs a display (X11 or Xvfb) and a running orchestrator (or designate-allinone).",
      "designate-ocu");
  app.add_option("--server", flags.server, "orchestrator HOST:PORT (default 127.0.0.1:50050)");
  app.add_option("--camera", flags.camera,
                 "camera id to start with (default: the first; n switches)");
  app.add_option("--client", flags.client_id,
                 "who you are, for the audit log (default designate-ocu@HOST)");
  app.add_option("--fps", flags.fps, "video frames per second to ask for (default 10)")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--scale", flags.scale, "window size relative to the camera image (default 1)")
      ->check(CLI::Range(0.1, 4.0));
  app.add_option("--standoff", flags.standoff_m,
                 "metres between end effector and object (default: the server's)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--snapshot-dir", flags.snapshot_dir,
                 "where p saves the window as ocu-N.png (default .)");
  app.add_option("--timeout-s", flags.timeout_s,
                 "deadline of Stop, Resume and ListCameras, seconds (default 10)");
  app.add_option("--ca", flags.ca,
                 "mutual TLS: PEM of the CA that signed the server's certificate");
  app.add_option("--cert", flags.cert, "mutual TLS: this OCU's certificate (PEM)");
  app.add_option("--key", flags.key, "mutual TLS: this OCU's private key (PEM)");
  app.add_option("--fleet", flags.fleet,
                 "fleet file (robots with their addresses and TLS files): m switches robots, a "
                 "band shows every robot's state");
  app.add_option("--robot", flags.robot,
                 "with --fleet: the robot to start on (default: the first)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (flags.client_id.empty()) flags.client_id = DefaultClientId();
  absl::StatusOr<std::vector<RobotLink>> robots = Robots(flags);
  if (!robots.ok()) {
    std::fprintf(stderr, "designate-ocu: %s\n", std::string(robots.status().message()).c_str());
    return 2;
  }
  size_t index = 0;
  for (size_t i = 0; i < robots->size(); ++i) {
    if ((*robots)[i].name == flags.robot) index = i;
  }
  if (!flags.robot.empty() && (*robots)[index].name != flags.robot) {
    std::fprintf(stderr, "designate-ocu: the fleet has no robot '%s'\n", flags.robot.c_str());
    return 2;
  }
  std::unique_ptr<ocu::FleetWatch> fleet;
  if (!flags.fleet.empty()) {
    std::vector<ocu::FleetWatch::Robot> watched;
    for (const RobotLink& r : *robots) watched.push_back({r.name, r.channel});
    fleet = std::make_unique<ocu::FleetWatch>(std::move(watched), 2.0);
  }
  // One robot at a time in the window; m moves on to the next one that answers. The window opens
  // once the first robot answered (a robot or camera that is not there needs no display).
  bool window = false;
  for (size_t tried = 0; tried < robots->size();) {
    const RobotLink& robot = (*robots)[index];
    auto stub = v1::Orchestrator::NewStub(robot.channel);
    absl::StatusOr<std::vector<std::string>> cameras = Cameras(*stub, flags.timeout_s);
    if (cameras.ok() && !flags.camera.empty() &&
        std::find(cameras->begin(), cameras->end(), flags.camera) == cameras->end()) {
      std::fprintf(stderr, "designate-ocu: no camera '%s' (the robot has %s)\n",
                   flags.camera.c_str(), absl::StrJoin(*cameras, ", ").c_str());
      return 2;
    }
    if (!cameras.ok()) {
      std::fprintf(stderr, "designate-ocu: ListCameras on %s: %s\n", robot.server.c_str(),
                   cameras.status().ToString().c_str());
      if (robots->size() == 1) return 1;
      ++tried;  // down: try the next robot.
      index = (index + 1) % robots->size();
      continue;
    }
    tried = 0;
    if (!window) cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    window = true;
    if (Ocu(flags, robot, *std::move(cameras), fleet.get()).Run() == Ended::kQuit) break;
    flags.camera.clear();  // --camera names the first robot's.
    index = (index + 1) % robots->size();
  }
  if (!window) return 1;  // no robot answered (each said why).
  cv::destroyAllWindows();
  return 0;
}
