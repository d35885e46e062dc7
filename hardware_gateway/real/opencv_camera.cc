// A video camera through OpenCV's VideoCapture (driver "opencv_camera"): a V4L2 device path
// (/dev/video0), an RTSP or HTTP URL (an IP camera, an analog camera behind an encoder), a
// GStreamer pipeline (any source containing '!'), or a video file, looping when `loop` is true.
// Calibration comes from a camera_info YAML. A capture thread keeps the newest frame, stamped
// when it was read, at the device's own rate (a file at `rate_hz`, else at its recorded rate), so
// Capture never waits on the device; it encodes that frame to JPEG once. A source that fails or
// ends is reopened with a backoff doubling up to `reconnect_max_s`; a frame older than
// `timeout_s` is not served (UNAVAILABLE naming the camera and why).
#include <atomic>
#include <chrono>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/real/reconnect.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/common/mutex.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

using Steady = std::chrono::steady_clock;

struct VideoOptions {
  std::string source;
  int api = cv::CAP_ANY;
  bool loop = false;
  bool is_file = false;
  double rate_hz = 0;  // 0: the file's recorded rate (files only).
  double timeout_s = 1.0;
  double reconnect_max_s = 5.0;
  int jpeg_quality = 90;
};

class OpenCvCamera final : public Camera {
 public:
  OpenCvCamera(std::string id, std::string frame_id, camera::CameraCalibration calibration,
               VideoOptions options, DeviceClock* clock)
      : id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        calibration_(std::move(calibration)),
        options_(std::move(options)),
        clock_(clock) {
    reader_ = std::thread([this] { ReadLoop(); });
  }
  ~OpenCvCamera() override {
    stop_ = true;
    reader_.join();
  }

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  const camera::CameraCalibration& calibration() const override { return calibration_; }
  double rate_hz() const override {
    const double measured = health_.Snapshot().rate_hz;
    return measured > 0 ? measured : (options_.rate_hz > 0 ? options_.rate_hz : 30.0);
  }
  DeviceHealth Health() const override { return health_.Snapshot(); }

  absl::StatusOr<CameraImage> Capture() override {
    MutexLock lock(&mutex_);
    const double age = (clock_->NowNs() - stamp_ns_) * 1e-9;
    if (frame_.empty() || age > options_.timeout_s) {
      return absl::UnavailableError(absl::StrCat(
          "camera '", id_, "' (opencv_camera, ", options_.source, ") has ",
          frame_.empty() ? "no frame yet" : absl::StrFormat("no frame for %.2f s", age), ": ",
          last_error_.empty() ? "waiting for the source" : last_error_));
    }
    if (encoded_sequence_ != sequence_) {
      std::vector<uchar> jpeg;
      cv::imencode(".jpg", frame_, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
      jpeg_.assign(jpeg.begin(), jpeg.end());
      encoded_sequence_ = sequence_;
    }
    return CameraImage{jpeg_, frame_.cols, frame_.rows, stamp_ns_};
  }

 private:
  void Fail(const std::string& what, const char* counter) {
    {
      MutexLock lock(&mutex_);
      last_error_ = what;
    }
    health_.Error(what, clock_->NowNs(), counter);
    health_.SetState(DeviceHealth::State::kDown, what);
  }

  void ReadLoop() {
    Backoff backoff(0.1, options_.reconnect_max_s);
    bool opened_before = false;
    while (!stop_ && !finished_) {
      if (Session(&opened_before)) backoff.Reset();
      SleepUnlessStopped(backoff.Next(), stop_);
    }
  }

  /// Opens the source and reads until it fails; true when it delivered frames.
  bool Session(bool* opened_before) {
    cv::VideoCapture capture;
    try {
      capture.open(options_.source, options_.api);
    } catch (const cv::Exception& e) {
      Fail(absl::StrCat("cannot open: ", e.what()), "open_failures");
      return false;
    }
    if (!capture.isOpened()) {
      Fail("cannot open the source", "open_failures");
      return false;
    }
    if (*opened_before) health_.Count("reconnects");
    *opened_before = true;
    double period = options_.rate_hz > 0 ? 1.0 / options_.rate_hz : 0;
    if (options_.is_file && period == 0) {
      const double fps = capture.get(cv::CAP_PROP_FPS);
      period = fps > 0 && fps < 1000 ? 1.0 / fps : 1.0 / 30;
    }
    health_.SetState(DeviceHealth::State::kOk, absl::StrCat("reading ", options_.source));
    bool delivered = false;
    Steady::time_point next = Steady::now();
    cv::Mat frame;
    while (!stop_) {
      bool ok = false;
      try {
        ok = capture.read(frame);
      } catch (const cv::Exception& e) {
        Fail(absl::StrCat("read failed: ", e.what()), "read_failures");
        return delivered;
      }
      if (!ok || frame.empty()) {
        if (options_.is_file && options_.loop && delivered) {
          capture.set(cv::CAP_PROP_POS_FRAMES, 0);
          if (capture.read(frame) && !frame.empty()) ok = true;
        }
        if (!ok) {
          finished_ = options_.is_file && !options_.loop && delivered;  // played once: done.
          Fail(options_.is_file ? "the video file ended" : "the source stopped delivering frames",
               "read_failures");
          return delivered;
        }
      }
      if (frame.cols != calibration_.width || frame.rows != calibration_.height) {
        Fail(absl::StrCat("frames are ", frame.cols, "x", frame.rows, " but the camera_info says ",
                          calibration_.width, "x", calibration_.height),
             "size_mismatches");
        return delivered;
      }
      if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
      const int64_t stamp = clock_->NowNs();
      {
        MutexLock lock(&mutex_);
        frame.copyTo(frame_);
        stamp_ns_ = stamp;
        ++sequence_;
        last_error_.clear();
      }
      health_.Tick(stamp);
      delivered = true;
      if (period > 0) {
        next += SteadySeconds(period);
        if (next < Steady::now()) next = Steady::now();
        std::this_thread::sleep_until(next);
      }
    }
    return delivered;
  }

  const std::string id_, frame_id_;
  const camera::CameraCalibration calibration_;
  const VideoOptions options_;
  DeviceClock* clock_;
  HealthRecorder health_;

  Mutex mutex_;  // the latest frame, shared with the reader thread.
  cv::Mat frame_ ABSL_GUARDED_BY(mutex_);
  int64_t stamp_ns_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t sequence_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t encoded_sequence_ ABSL_GUARDED_BY(mutex_) = 0;
  std::string jpeg_ ABSL_GUARDED_BY(mutex_);
  std::string last_error_ ABSL_GUARDED_BY(mutex_);

  std::atomic<bool> stop_{false};
  bool finished_ = false;  // the reader thread's own: a file without loop has played.
  std::thread reader_;
};

absl::StatusOr<int> ReadApi(const config::ConfigNode& node, const std::string& source) {
  absl::StatusOr<std::string> api = node.String("api", "auto");
  if (!api.ok()) return api.status();
  if (*api == "auto") {
    if (source.find('!') != std::string::npos) return static_cast<int>(cv::CAP_GSTREAMER);
    if (source.rfind("/dev/video", 0) == 0) return static_cast<int>(cv::CAP_V4L2);
    return static_cast<int>(cv::CAP_ANY);
  }
  if (*api == "v4l2") return static_cast<int>(cv::CAP_V4L2);
  if (*api == "gstreamer") return static_cast<int>(cv::CAP_GSTREAMER);
  if (*api == "ffmpeg") return static_cast<int>(cv::CAP_FFMPEG);
  if (*api == "mjpeg") return static_cast<int>(cv::CAP_OPENCV_MJPEG);
  return node.Error("api",
                    absl::StrCat("'", *api, "' is not auto, v4l2, gstreamer, ffmpeg or mjpeg"));
}

absl::StatusOr<std::unique_ptr<Camera>> MakeOpenCvCamera(const config::ConfigNode& node,
                                                         RigContext& context) {
  if (absl::Status s =
          node.CheckKeys({"id", "driver", "frame_id", "source", "api", "loop", "camera_info_file",
                          "rate_hz", "timeout_s", "reconnect_max_s", "jpeg_quality"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> id = node.String("id", "camera");
  absl::StatusOr<std::string> frame_id = node.String("frame_id", "");
  absl::StatusOr<std::string> source = node.String("source", "");
  absl::StatusOr<std::string> info_file = node.String("camera_info_file", "");
  absl::StatusOr<std::string> loop = node.String("loop", "false");
  for (const auto* v : {&id, &frame_id, &source, &info_file, &loop}) {
    if (!v->ok()) return v->status();
  }
  if (source->empty()) return node.Error("source", "needs a device path, URL, pipeline or file");
  if (!context.model->HasLink(*frame_id))
    return node.Error("frame_id", absl::StrCat("'", *frame_id, "' is not a link of the URDF"));
  if (info_file->empty())
    return node.Error("camera_info_file", "a real camera needs its calibration");
  absl::StatusOr<camera::NamedCalibration> calibration =
      camera::LoadCameraInfoYaml(context.Resolve(*info_file));
  if (!calibration.ok())
    return node.Error("camera_info_file", std::string(calibration.status().message()));
  if (*loop != "true" && *loop != "false") return node.Error("loop", "must be true or false");
  VideoOptions o;
  o.loop = *loop == "true";
  const bool url = source->find("://") != std::string::npos;
  const bool device = source->rfind("/dev/", 0) == 0;
  const bool pipeline = source->find('!') != std::string::npos;
  o.is_file = !url && !device && !pipeline;
  o.source = o.is_file ? context.Resolve(*source) : *source;
  absl::StatusOr<int> api = ReadApi(node, o.source);
  if (!api.ok()) return api.status();
  o.api = *api;
  double quality = o.jpeg_quality;
  if (absl::Status s = node.ReadInRange({{"rate_hz", &o.rate_hz, 0, 1000},
                                         {"timeout_s", &o.timeout_s, 0.01, 60},
                                         {"reconnect_max_s", &o.reconnect_max_s, 0.1, 600},
                                         {"jpeg_quality", &quality, 1, 100}});
      !s.ok()) {
    return s;
  }
  o.jpeg_quality = static_cast<int>(quality);
  return std::make_unique<OpenCvCamera>(*id, *frame_id, calibration->calibration, o, context.clock);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(Camera, "opencv_camera", MakeOpenCvCamera);

}  // namespace designate::hardware
