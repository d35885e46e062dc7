#include "client/ocu/view.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/overlay.h"
#include "libs/camera/image_codec_cv.h"

namespace designate::ocu {
namespace {

const cv::Scalar kWhite(255, 255, 255), kGrey(110, 110, 110), kGreen(60, 200, 60),
    kYellow(0, 210, 255), kRed(40, 40, 230), kPanel(35, 35, 35);

void Text(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& color,
          double scale = 0.55) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

// `text` broken at spaces into lines no wider than `width` pixels at `scale` (a word longer than
// that is cut).
std::vector<std::string> Wrapped(const std::string& text, int width, double scale) {
  std::vector<std::string> lines;
  std::string line;
  const auto fits = [&](const std::string& candidate) {
    int baseline = 0;
    return cv::getTextSize(candidate, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width <= width;
  };
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (fits(candidate) || line.empty()) {
      line = candidate;
    } else {
      lines.push_back(line);
      line = word;
    }
    at = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// The live video in a corner while the clicked frame is frozen on screen.
void LiveInset(cv::Mat& video, const cv::Mat& live) {
  if (live.empty()) return;
  cv::Mat small;
  cv::resize(live, small, cv::Size(video.cols / 4, video.rows / 4), 0, 0, cv::INTER_AREA);
  const cv::Rect where(video.cols - small.cols - 10, 40, small.cols, small.rows);
  small.copyTo(video(where));
  cv::rectangle(video, where, kWhite, 1);
  Text(video, "LIVE", where.tl() + cv::Point(6, 18), kWhite);
}

// What the tints mean, at the video's bottom left.
void ReachLegend(cv::Mat& video, const v1::ReachView& reach) {
  const std::string now = reach.reachable_now() > 0 ? "green: the arm reaches it from here"
                                                    : "nothing in view is within the arm's reach";
  const std::string after = reach.after_approach() > 0 ? "   blue: after an approach" : "";
  const cv::Point at(10, video.rows - 12);
  cv::putText(video, now + after, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  Text(video, now + after, at, kWhite, 0.5);
}

void Panel(cv::Mat& panel, const OcuSession& session) {
  panel.setTo(kPanel);
  int x = 10;
  for (const StageProgress& s : session.stages()) {
    const std::string name = v1::Stage_Name(s.stage);
    const cv::Scalar color = s.state == StageProgress::State::kDone      ? kGreen
                             : s.state == StageProgress::State::kRunning ? kYellow
                             : s.state == StageProgress::State::kFailed  ? kRed
                                                                         : kGrey;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(name, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
    cv::rectangle(panel, cv::Rect(x, 8, size.width + 14, 24), color,
                  s.state == StageProgress::State::kPending ? 1 : -1);
    Text(panel, name, {x + 7, 25},
         s.state == StageProgress::State::kPending ? kGrey : cv::Scalar(0, 0, 0), 0.5);
    x += size.width + 20;
  }
  // The latest log lines, wrapped to the panel's width (a long message is never cut at the
  // window's edge): as many rows as fit, the newest last.
  constexpr size_t kRows = 4;
  std::vector<std::string> rows;
  const auto& log = session.log();
  for (size_t i = log.size(); i-- > 0 && rows.size() < kRows;) {
    std::vector<std::string> lines = Wrapped(log[i], panel.cols - 20, 0.5);
    rows.insert(rows.begin(), lines.begin(), lines.end());
  }
  if (rows.size() > kRows) rows.erase(rows.begin(), rows.end() - kRows);
  int y = 52;
  for (const std::string& row : rows) {
    Text(panel, row, {10, y}, kWhite, 0.5);
    y += 18;
  }
  Text(panel,
       "click: plan  e/Enter: execute  a: accept approach  SPACE: STOP  r: resume  c/Esc: "
       "cancel/clear  n: next camera  m: next robot  h: reach shading  p: save view  q: quit",
       {10, panel.rows - 8}, kGrey, 0.45);
}

}  // namespace

cv::Mat DecodeFrame(const std::string& jpeg) { return camera::DecodeImage(jpeg); }

cv::Mat ComposeView(const cv::Mat& live, const cv::Mat& clicked, const std::string& camera_id,
                    const OcuSession& session, const v1::ReachView* reach) {
  // Planning and the plan itself are shown on the frame that was clicked: the camera may have moved
  // since (the sensor head aims), and the POIs were computed for that frame's pose.
  const bool frozen = session.clicked().has_value() && session.mode() != Mode::kLive &&
                      session.mode() != Mode::kExecuting;
  cv::Mat video = frozen ? clicked.clone() : live.clone();
  if (video.empty()) video = cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  if (frozen) {
    client::DrawClick(video, session.clicked()->pixel);
    if (session.result().has_value()) client::DrawPois(video, *session.result());
    if (session.suggestion().has_value()) {
      client::DrawApproach(video, *session.suggestion());
      client::DrawPois(video, *session.suggestion());
    }
    LiveInset(video, live);
  } else {
    if (session.shade_reach() && reach != nullptr && reach->camera_id() == camera_id &&
        session.mode() != Mode::kExecuting && !session.robot_moving() && !live.empty()) {
      // Not while the robot moves: the shading is of the pose it had.
      client::DrawReach(video, *reach);
      ReachLegend(video, *reach);
    }
    // Another client's plan, on the camera it was made on.
    if (session.observed_result().has_value() && session.observed_camera() == camera_id)
      client::DrawPois(video, *session.observed_result());
  }
  const cv::Scalar banner = session.stopped()                    ? kRed
                            : session.mode() == Mode::kExecuting ? cv::Scalar(0, 120, 200)
                            : session.mode() == Mode::kFailed    ? cv::Scalar(0, 0, 140)
                                                                 : cv::Scalar(0, 0, 0);
  std::string headline = absl::StrCat(camera_id, "  ", session.Headline());
  if (live.empty()) headline += "  (no video)";
  client::DrawBanner(video, headline, banner);
  // A device down or degraded gets a red band of its own under the mode's.
  int row = 1;
  if (!session.device_warning().empty())
    client::DrawBanner(video, session.device_warning(), kRed, row++);
  // What other clients do with the robot (WatchDesignations).
  if (const std::string watch = session.WatchLine(); !watch.empty())
    client::DrawBanner(video, watch, cv::Scalar(90, 50, 0), row++);
  if (!session.fleet_line().empty())
    client::DrawBanner(video, session.fleet_line(), cv::Scalar(60, 60, 60), row);
  cv::Mat view(video.rows + kPanelHeight, video.cols, CV_8UC3);
  video.copyTo(view(cv::Rect(0, 0, video.cols, video.rows)));
  cv::Mat panel = view(cv::Rect(0, video.rows, video.cols, kPanelHeight));
  Panel(panel, session);
  return view;
}

}  // namespace designate::ocu
