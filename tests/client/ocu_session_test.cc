// designate-ocu's state machine and view, without a window or a server.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "client/ocu/session.h"
#include "client/ocu/view.h"

namespace designate::ocu {
namespace {

std::string Jpeg(const cv::Scalar& bgr, int width = 320, int height = 240) {
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", cv::Mat(height, width, CV_8UC3, bgr), bytes);
  return {bytes.begin(), bytes.end()};
}

v1::Frame FrameOf(const cv::Scalar& bgr, int64_t stamp_ns = 1'700'000'000'000'000'000) {
  v1::Frame f;
  f.set_camera_id("mast_camera");
  f.set_width(320);
  f.set_height(240);
  f.set_stamp_ns(stamp_ns);
  f.set_jpeg(Jpeg(bgr));
  return f;
}

v1::DesignateEvent Event(v1::Stage stage, bool executed = false) {
  v1::DesignateEvent e;
  e.set_stage(stage);
  e.set_message("progress");
  if (stage == v1::DONE) {
    e.mutable_result()->set_designation_id("d-1");
    e.mutable_result()->set_executed(executed);
  }
  return e;
}

StageProgress::State StateOf(const OcuSession& s, v1::Stage stage) {
  for (const StageProgress& p : s.stages()) {
    if (p.stage == stage) return p.state;
  }
  ADD_FAILURE() << "no stage " << v1::Stage_Name(stage);
  return StageProgress::State::kPending;
}

void RunToDone(OcuSession& s, bool executed) {
  for (v1::Stage stage :
       {v1::RAY, v1::ESTIMATE, v1::AIM, v1::SCAN, v1::REFINE, v1::GOAL, v1::IK, v1::PLAN}) {
    s.OnEvent(Event(stage));
  }
  if (executed) s.OnEvent(Event(v1::MOVE));
  s.OnEvent(Event(v1::DONE, executed));
  s.OnFinished(absl::OkStatus());
}

TEST(OcuSessionTest, ClickPlansOnTheClickedFrame) {
  OcuSession s;
  s.set_client_id("op-1");
  const v1::Frame frame = FrameOf({0, 0, 255}, 42);
  ASSERT_EQ(s.OnClick(frame, 100.5, 60), Command::kDesignate);
  EXPECT_EQ(s.mode(), Mode::kPlanning);
  EXPECT_FALSE(s.request().execute());
  EXPECT_EQ(s.request().camera_id(), "mast_camera");
  EXPECT_EQ(s.request().frame_stamp_ns(), 42);
  EXPECT_DOUBLE_EQ(s.request().pixel().u(), 100.5);
  EXPECT_DOUBLE_EQ(s.request().pixel().v(), 60);
  EXPECT_EQ(s.request().client_id(), "op-1");
  EXPECT_EQ(StateOf(s, v1::RAY), StageProgress::State::kRunning);
  EXPECT_EQ(StateOf(s, v1::PLAN), StageProgress::State::kPending);
  for (const StageProgress& p : s.stages())
    EXPECT_NE(p.stage, v1::MOVE) << "a plan has no MOVE stage";
}

// An object out of reach: the APPROACH event's suggestion is kept with the failure, the headline
// says what `a` does, and `a` sends the same click executed with the base allowed to drive.
TEST(OcuSessionTest, ASuggestedApproachIsAcceptedWithA) {
  OcuSession s;
  const v1::Frame shown = FrameOf(cv::Scalar(10, 20, 30));
  ASSERT_EQ(s.OnClick(shown, 100, 120), Command::kDesignate);
  EXPECT_EQ(s.OnKey('a'), Command::kNone);  // nothing suggested yet.
  for (v1::Stage stage : {v1::RAY, v1::ESTIMATE, v1::AIM, v1::SCAN, v1::REFINE, v1::GOAL, v1::IK})
    s.OnEvent(Event(stage));
  v1::DesignateEvent approach = Event(v1::APPROACH);
  approach.mutable_approach()->set_forward_m(0.3);
  approach.mutable_approach()->set_drive_time_s(1.5);
  s.OnEvent(approach);
  EXPECT_EQ(StateOf(s, v1::APPROACH), StageProgress::State::kDone);
  s.OnFinished(absl::OutOfRangeError("IK: no solution; APPROACH: out of the arm's reach"));
  EXPECT_EQ(s.mode(), Mode::kFailed);
  ASSERT_TRUE(s.suggested_approach().has_value());
  EXPECT_NE(s.Headline().find("a drives 0.30 m forward"), std::string::npos) << s.Headline();
  ASSERT_EQ(s.OnKey('a'), Command::kDesignate);
  EXPECT_TRUE(s.request().execute());
  EXPECT_TRUE(s.request().allow_base_motion());
  EXPECT_EQ(s.request().pixel().u(), 100);
  EXPECT_EQ(s.request().frame_stamp_ns(), shown.stamp_ns());
  EXPECT_EQ(s.mode(), Mode::kExecuting);
  EXPECT_FALSE(s.suggested_approach().has_value());
}

v1::WatchEvent Watched(const std::string& id, const std::string& client) {
  v1::WatchEvent w;
  w.set_designation_id(id);
  w.set_client_id(client);
  return w;
}

// A second OCU sees the first one's designation: its stages in the log, the arm's holder in the
// banner line, its plan drawn once DONE; its own designation (the same request) is not echoed.
TEST(OcuSessionTest, AnotherClientsDesignationIsWatchedAndOwnOnesAreNotEchoed) {
  OcuSession s;
  v1::WatchEvent activity;
  activity.mutable_activity()->set_controlling_client("ocu-2");
  activity.mutable_activity()->set_arm_moving(true);
  s.OnWatched(activity);
  EXPECT_EQ(s.WatchLine(), "arm held by ocu-2, robot moving");
  EXPECT_TRUE(s.robot_moving());
  s.set_default_camera("mast_camera");
  v1::WatchEvent started = Watched("d7", "ocu-2");
  started.mutable_started()->set_execute(true);  // no camera_id: the robot's first.
  s.OnWatched(started);
  v1::WatchEvent plan = Watched("d7", "ocu-2");
  *plan.mutable_event() = Event(v1::PLAN);
  s.OnWatched(plan);
  EXPECT_EQ(s.WatchLine(), "arm held by ocu-2, robot moving; watching ocu-2's designation at PLAN");
  EXPECT_EQ(s.log().back(), "[ocu-2] PLAN: progress");
  v1::WatchEvent done = Watched("d7", "ocu-2");
  *done.mutable_event() = Event(v1::DONE, true);
  s.OnWatched(done);
  ASSERT_TRUE(s.observed_result().has_value());
  EXPECT_EQ(s.observed_camera(), "mast_camera");
  v1::WatchEvent finished = Watched("d7", "ocu-2");
  finished.mutable_finished()->set_outcome("OK");
  s.OnWatched(finished);
  EXPECT_EQ(s.log().back(), "[ocu-2] finished OK");
  EXPECT_EQ(s.mode(), Mode::kLive) << "watching changes nothing of this session's own";

  // This session's own designation comes back through the watch too: left out.
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}, 99), 50, 60), Command::kDesignate);
  const size_t logged = s.log_total();
  v1::WatchEvent own = Watched("d8", "designate-ocu");
  *own.mutable_started() = s.request();
  s.OnWatched(own);
  v1::WatchEvent own_ray = Watched("d8", "designate-ocu");
  *own_ray.mutable_event() = Event(v1::RAY);
  s.OnWatched(own_ray);
  EXPECT_EQ(s.log_total(), logged) << s.log().back();
  EXPECT_EQ(s.observed_camera(), "mast_camera");
}

TEST(OcuSessionTest, ClicksOutsideTheFrameAreIgnored) {
  OcuSession s;
  const v1::Frame frame = FrameOf({0, 0, 255});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto [u, v] :
       {std::pair{-1.0, 10.0}, {10.0, -0.5}, {320.0, 10.0}, {10.0, 240.0}, {nan, 10.0}}) {
    EXPECT_EQ(s.OnClick(frame, u, v), Command::kNone) << u << ", " << v;
    EXPECT_EQ(s.mode(), Mode::kLive);
  }
  v1::Frame no_video = frame;
  no_video.clear_jpeg();
  EXPECT_EQ(s.OnClick(no_video, 10, 10), Command::kNone);
}

TEST(OcuSessionTest, StagesAdvanceAsEventsStream) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  s.OnEvent(Event(v1::RAY));
  s.OnEvent(Event(v1::ESTIMATE));
  EXPECT_EQ(StateOf(s, v1::RAY), StageProgress::State::kDone);
  EXPECT_EQ(StateOf(s, v1::ESTIMATE), StageProgress::State::kDone);
  EXPECT_EQ(StateOf(s, v1::AIM), StageProgress::State::kRunning);
  EXPECT_EQ(StateOf(s, v1::SCAN), StageProgress::State::kPending);
  // A reused map reports SCAN without AIM: AIM counts as done too.
  s.OnEvent(Event(v1::SCAN));
  EXPECT_EQ(StateOf(s, v1::AIM), StageProgress::State::kDone);
  EXPECT_EQ(StateOf(s, v1::REFINE), StageProgress::State::kRunning);
}

TEST(OcuSessionTest, BusyWhileRunning) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  EXPECT_EQ(s.OnClick(FrameOf({0, 0, 255}), 20, 20), Command::kNone);
  EXPECT_DOUBLE_EQ(s.request().pixel().u(), 10);
  EXPECT_EQ(s.OnKey('n'), Command::kNone) << "no camera switch mid-designation";
  EXPECT_EQ(s.OnKey('e'), Command::kNone) << "no execute before the plan is done";
  EXPECT_EQ(s.OnKey('c'), Command::kCancel);
  EXPECT_EQ(s.OnKey(27), Command::kCancel);
}

TEST(OcuSessionTest, PlanThenExecuteTheSameClick) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}, 77), 150, 90), Command::kDesignate);
  RunToDone(s, false);
  EXPECT_EQ(s.mode(), Mode::kPlanned);
  ASSERT_TRUE(s.result().has_value());
  EXPECT_EQ(s.result()->designation_id(), "d-1");
  ASSERT_EQ(s.OnKey('e'), Command::kDesignate);
  EXPECT_EQ(s.mode(), Mode::kExecuting);
  EXPECT_TRUE(s.request().execute());
  EXPECT_EQ(s.request().frame_stamp_ns(), 77)
      << "the camera pose of the frame the operator clicked";
  EXPECT_DOUBLE_EQ(s.request().pixel().u(), 150);
  EXPECT_EQ(StateOf(s, v1::MOVE), StageProgress::State::kPending);
  RunToDone(s, true);
  EXPECT_EQ(s.mode(), Mode::kLive);
  EXPECT_EQ(s.OnKey('e'), Command::kNone) << "an executed plan is not executed twice";
}

TEST(OcuSessionTest, FailureMarksTheRunningStage) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  s.OnEvent(Event(v1::RAY));
  s.OnFinished(absl::UnavailableError("ESTIMATE: perception is unavailable"));
  EXPECT_EQ(s.mode(), Mode::kFailed);
  EXPECT_EQ(StateOf(s, v1::ESTIMATE), StageProgress::State::kFailed);
  EXPECT_EQ(StateOf(s, v1::AIM), StageProgress::State::kPending);
  EXPECT_NE(s.log().back().find("UNAVAILABLE"), std::string::npos) << s.log().back();
  EXPECT_NE(s.log().back().find("perception"), std::string::npos) << s.log().back();
  EXPECT_EQ(s.OnKey('e'), Command::kNone);
  EXPECT_EQ(s.OnClick(FrameOf({0, 0, 255}), 12, 12), Command::kDesignate)
      << "a new click after a failure";
}

TEST(OcuSessionTest, DoneWithoutResultIsAFailure) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  s.OnFinished(absl::OkStatus());
  EXPECT_EQ(s.mode(), Mode::kFailed);
}

TEST(OcuSessionTest, SpaceStopsInEveryMode) {
  OcuSession s;
  EXPECT_EQ(s.OnKey(' '), Command::kStop);
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  EXPECT_EQ(s.OnKey(' '), Command::kStop);
  RunToDone(s, false);
  EXPECT_EQ(s.OnKey(' '), Command::kStop);
  ASSERT_EQ(s.OnKey('e'), Command::kDesignate);
  EXPECT_EQ(s.OnKey(' '), Command::kStop);
  s.OnFinished(absl::AbortedError("MOVE: stopped"));
  EXPECT_EQ(s.OnKey(' '), Command::kStop);
  s.OnStopped(absl::OkStatus());
  EXPECT_TRUE(s.stopped());
  EXPECT_NE(s.Headline().find("STOPPED"), std::string::npos);
  s.OnResumed(absl::OkStatus());
  EXPECT_FALSE(s.stopped());
  s.OnStopped(absl::UnavailableError("orchestrator down"));
  EXPECT_FALSE(s.stopped()) << "a failed Stop must not look like a stop";
  EXPECT_NE(s.log().back().find("STOP FAILED"), std::string::npos);
}

TEST(OcuSessionTest, ClearReturnsToLive) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  RunToDone(s, false);
  EXPECT_EQ(s.OnKey('c'), Command::kNone);
  EXPECT_EQ(s.mode(), Mode::kLive);
  EXPECT_FALSE(s.clicked().has_value());
  EXPECT_FALSE(s.result().has_value());
}

TEST(OcuSessionTest, LogKeepsTheLatestLines) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  RunToDone(s, false);
  EXPECT_EQ(s.log().size(), 1u + 9u + 1u);  // the click, nine events, the outcome.
  EXPECT_EQ(s.log_total(), s.log().size());
  EXPECT_NE(s.log().back().find("planned d-1"), std::string::npos) << s.log().back();
  ASSERT_EQ(s.OnKey('e'), Command::kDesignate);
  for (int i = 0; i < 300; ++i) s.OnClick(FrameOf({0, 0, 255}), 10, 10);  // each refusal is logged.
  EXPECT_EQ(s.log().size(), OcuSession::kLogLimit);
  EXPECT_EQ(s.log_total(), 312u);
  EXPECT_NE(s.log().back().find("busy"), std::string::npos) << s.log().back();
}

// The clicked frame, decoded, as the window keeps it.
cv::Mat Clicked(const OcuSession& s) {
  return s.clicked() ? DecodeFrame(s.clicked()->frame.jpeg()) : cv::Mat();
}

// The colour of the view at (x, y), as B, G, R.
cv::Vec3b At(const cv::Mat& view, int x, int y) { return view.at<cv::Vec3b>(y, x); }

TEST(OcuViewTest, PlanIsShownOnTheClickedFrameWithLiveInset) {
  OcuSession s;
  const cv::Mat live(240, 320, CV_8UC3, cv::Scalar(255, 0, 0));  // blue.
  const cv::Mat idle = ComposeView(live, Clicked(s), "mast_camera", s);
  ASSERT_EQ(idle.rows, 240 + kPanelHeight);
  ASSERT_EQ(idle.cols, 320);
  EXPECT_GT(At(idle, 20, 200)[0], 200) << "live video while idle";

  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 100, 100),
            Command::kDesignate);  // clicked a red frame.
  const cv::Mat planning = ComposeView(live, Clicked(s), "mast_camera", s);
  EXPECT_GT(At(planning, 20, 200)[2], 200) << "the clicked frame, frozen, while planning";
  EXPECT_LT(At(planning, 20, 200)[0], 60);
  EXPECT_GT(At(planning, 320 - 10 - 40, 40 + 30)[0], 200)
      << "the live inset in the top right corner";
  EXPECT_GT(At(planning, 100, 100)[1], 200) << "the click's white cross";

  RunToDone(s, false);
  ASSERT_EQ(s.OnKey('e'), Command::kDesignate);
  const cv::Mat executing = ComposeView(live, Clicked(s), "mast_camera", s);
  EXPECT_GT(At(executing, 20, 200)[0], 200) << "live video while the arm moves";
}

v1::GetDiagnosticsResponse Devices(v1::DeviceDiagnostics::State lidar_state) {
  v1::GetDiagnosticsResponse diagnostics;
  v1::DeviceDiagnostics* camera = diagnostics.add_devices();
  camera->set_id("mast_camera");
  camera->set_driver("sim");
  camera->set_state(v1::DeviceDiagnostics::OK);
  v1::DeviceDiagnostics* lidar = diagnostics.add_devices();
  lidar->set_id("lidar");
  lidar->set_driver("hokuyo_scip2");
  lidar->set_state(lidar_state);
  lidar->set_detail("cannot connect to tcp 127.0.0.1:10940: Connection refused");
  return diagnostics;
}

TEST(OcuViewTest, ADeviceThatIsDownGetsARedBandNamingIt) {
  OcuSession s;
  const cv::Mat live(240, 320, CV_8UC3, cv::Scalar(255, 0, 0));  // blue.
  s.OnDiagnostics(Devices(v1::DeviceDiagnostics::OK));
  EXPECT_EQ(s.device_warning(), "");
  EXPECT_GT(At(ComposeView(live, Clicked(s), "mast_camera", s), 300, 32)[0], 200)
      << "video under the banner while every device is ok";
  s.OnDiagnostics(Devices(v1::DeviceDiagnostics::DOWN));
  EXPECT_EQ(s.device_warning(),
            "DEVICE lidar down (hokuyo_scip2: cannot connect to tcp 127.0.0.1:10940: Connection "
            "refused)");
  const cv::Vec3b band = At(ComposeView(live, Clicked(s), "mast_camera", s), 300, 32);
  EXPECT_GT(band[2], 200) << "a red band below the mode's";
  EXPECT_LT(band[0], 80);
  s.OnDiagnostics(Devices(v1::DeviceDiagnostics::DEGRADED));
  EXPECT_NE(s.device_warning().find("lidar degraded"), std::string::npos) << s.device_warning();
  s.OnDiagnostics(Devices(v1::DeviceDiagnostics::OK));
  EXPECT_EQ(s.device_warning(), "") << "the band goes when the device is back";
}

v1::ReachView FourCells(const std::string& camera_id) {
  v1::ReachView view;
  view.set_camera_id(camera_id);
  view.set_width(320);
  view.set_height(240);
  view.set_columns(2);
  view.set_rows(2);
  for (v1::Reach r :
       {v1::REACH_NOW, v1::REACH_AFTER_APPROACH, v1::REACH_BEYOND, v1::REACH_NO_SURFACE}) {
    view.add_cells(r);
  }
  view.set_reachable_now(1);
  view.set_after_approach(1);
  return view;
}

// Live video is tinted green where the arm reaches now and blue where it would after an
// approach; other cells, another camera's view, and `h` leave the video as it is.
TEST(OcuViewTest, TheLiveVideoIsShadedWithTheArmsReach) {
  OcuSession s;
  const cv::Mat live(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  const v1::ReachView reach = FourCells("mast_camera");
  const cv::Mat shaded = ComposeView(live, Clicked(s), "mast_camera", s, &reach);
  const cv::Vec3b now = At(shaded, 60, 80), after = At(shaded, 260, 80),
                  beyond = At(shaded, 60, 160);
  EXPECT_GT(now[1], now[0] + 20) << "green where the arm reaches now";
  EXPECT_GT(now[1], now[2] + 20);
  EXPECT_GT(after[0], after[2] + 10) << "a faint blue after an approach";
  EXPECT_EQ(beyond, cv::Vec3b(100, 100, 100)) << "beyond: untouched";
  EXPECT_EQ(At(ComposeView(live, Clicked(s), "wrist_camera", s, &reach), 60, 80),
            cv::Vec3b(100, 100, 100))
      << "another camera's reach is not drawn";
  EXPECT_EQ(s.OnKey('h'), Command::kNone);
  EXPECT_FALSE(s.shade_reach());
  EXPECT_EQ(At(ComposeView(live, Clicked(s), "mast_camera", s, &reach), 60, 80),
            cv::Vec3b(100, 100, 100))
      << "h turns the shading off";
}

// A suggestion comes with the result so far: where the robot would stand is drawn on the clicked
// frame, through the clicked camera's model and pose.
TEST(OcuViewTest, WhereTheRobotWouldStandIsDrawnOnTheClickedFrame) {
  OcuSession s;
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 10, 10), Command::kDesignate);
  v1::DesignateEvent approach = Event(v1::APPROACH);
  v1::DesignateResult* result = approach.mutable_result();
  v1::CameraInfo* info = result->mutable_camera_info();
  info->set_width(320);
  info->set_height(240);
  info->set_distortion_model("plumb_bob");
  for (double k : {200.0, 0.0, 160.0, 0.0, 200.0, 120.0, 0.0, 0.0, 1.0}) info->add_k(k);
  result->mutable_camera_pose()->mutable_transform()->mutable_rotation()->set_w(1);  // B = C.
  // A 1 x 0.6 m footprint 2 m ahead: corners at pixels (110, 90) to (210, 150). One corner lies
  // behind the camera's near plane (cut there, not wrapped round).
  v1::Approach* suggested = approach.mutable_approach();
  for (auto [x, y, z] :
       {std::tuple{-0.5, -0.3, 2.0}, {0.5, -0.3, 2.0}, {0.5, 0.3, 2.0}, {-0.5, 0.3, 2.0}}) {
    v1::Point* p = suggested->add_outline();
    p->set_x(x);
    p->set_y(y);
    p->set_z(z);
  }
  s.OnEvent(approach);
  s.OnFinished(absl::OutOfRangeError("APPROACH: out of the arm's reach from here"));
  ASSERT_TRUE(s.suggestion().has_value());
  const cv::Mat view = ComposeView(cv::Mat(), Clicked(s), "mast_camera", s);
  const cv::Vec3b edge = At(view, 180, 90), inside = At(view, 130, 110);
  EXPECT_GT(edge[0], 200) << "the outline's top edge, in cyan";
  EXPECT_GT(edge[1], 200);
  EXPECT_LT(edge[2], 80);
  EXPECT_GT(inside[2], 200) << "the clicked frame inside it";
  // A corner behind the camera: the drawing is cut, and still draws the part in front.
  suggested->mutable_outline(0)->set_z(-1.0);
  s.OnEvent(approach);
  const cv::Mat cut_view = ComposeView(cv::Mat(), Clicked(s), "mast_camera", s);
  const cv::Vec3b cut = At(cut_view, 210, 120);
  EXPECT_GT(cut[0], 200) << "the right edge, whole";
  EXPECT_EQ(s.OnKey('c'), Command::kNone);
  EXPECT_FALSE(s.suggestion().has_value());
}

// m moves to the next robot of the fleet, never while a designation runs; the fleet's band is
// drawn under the banner.
TEST(OcuViewTest, MSwitchesRobotsWhenIdleAndTheFleetBandIsDrawn) {
  OcuSession s;
  EXPECT_EQ(s.OnKey('m'), Command::kNextRobot);
  ASSERT_EQ(s.OnClick(FrameOf({0, 0, 255}), 50, 60), Command::kDesignate);
  EXPECT_EQ(s.OnKey('m'), Command::kNone) << "not while planning";
  s.OnFinished(absl::CancelledError("cancelled"));
  EXPECT_EQ(s.OnKey('c'), Command::kNone);
  const cv::Mat live(240, 320, CV_8UC3, cv::Scalar(255, 0, 0));  // blue.
  EXPECT_GT(At(ComposeView(live, Clicked(s), "mast_camera", s), 300, 58)[0], 200) << "no band";
  s.set_fleet_line("*alpha: arm free  |  bravo: DOWN (unreachable)");
  const cv::Vec3b band = At(ComposeView(live, Clicked(s), "mast_camera", s), 300, 58);
  EXPECT_LT(band[0], 100) << "the fleet's grey band over the video";
}

TEST(OcuViewTest, NoVideoStillDrawsAWindow) {
  OcuSession s;
  const cv::Mat view = ComposeView(cv::Mat(), Clicked(s), "mast_camera", s);
  EXPECT_EQ(view.rows, 480 + kPanelHeight);
  EXPECT_TRUE(DecodeFrame("not a jpeg").empty());
  EXPECT_TRUE(DecodeFrame("").empty());
}

}  // namespace
}  // namespace designate::ocu
