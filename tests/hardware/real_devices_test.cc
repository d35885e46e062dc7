// The real drivers (hokuyo_scip2, flir_ptu, opencv_camera) against their wire-protocol emulators
// on loopback, in real time: sweeps posed at each line's time, the limits the unit reports,
// Stop, and the faults a real device has (a drop mid-sweep, bad sums, a stall, garbage, a
// refusal), each ending in the right code naming the device and recovering without a restart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/emulators/emulated_rig.h"
#include "hardware_gateway/rig.h"
#include "tests/support/wait.h"

namespace designate::hardware {
namespace {

using emulator::EmulatedRig;
using ::testing::HasSubstr;

class RealDevicesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<EmulatedRig>> emulated = EmulatedRig::Start();
    ASSERT_TRUE(emulated.ok()) << emulated.status();
    emulated_ = *std::move(emulated);
    absl::StatusOr<std::unique_ptr<Rig>> rig =
        BuildRig(YAML::Load(emulated_->GatewaySection()), "");
    ASSERT_TRUE(rig.ok()) << rig.status();
    rig_ = *std::move(rig);
  }

  /// A short sweep (0.15 rad of tilt, about 0.4 s at 0.35 rad/s).
  absl::StatusOr<std::vector<ScanLine>> Sweep(double tilt_min = 0.35, double tilt_max = 0.5) {
    std::vector<ScanLine> lines;
    absl::StatusOr<double> took =
        rig_->range_sensor()->Sweep({0.0, tilt_min, tilt_max}, [&](ScanLine line) {
          lines.push_back(std::move(line));
          return true;
        });
    if (!took.ok()) return took.status();
    return lines;
  }

  std::unique_ptr<EmulatedRig> emulated_;
  std::unique_ptr<Rig> rig_;
};

TEST_F(RealDevicesTest, TheLimitsAndTheFieldAreTheDevicesOwn) {
  PanTilt* ptu = rig_->pan_tilt();
  // The built-in URDF's limits, rounded inwards to whole steps by the emulated unit.
  const double step = 185.1428 * M_PI / (180 * 3600);
  EXPECT_NEAR(ptu->tilt_limits().upper,
              rig_->model().joint(*rig_->model().FindJoint("ptu_tilt")).limits.upper, step);
  EXPECT_LE(ptu->tilt_limits().upper,
            rig_->model().joint(*rig_->model().FindJoint("ptu_tilt")).limits.upper);
  const geometry::FieldOfView& view = rig_->range_sensor()->view();
  EXPECT_NEAR(view.horizontal_max_rad, 135 * M_PI / 180, 1e-9);
  EXPECT_NEAR(view.max_range_m, 30.0, 1e-9);
  EXPECT_EQ(rig_->range_sensor()->Health().state, DeviceHealth::State::kOk);
  EXPECT_THAT(rig_->range_sensor()->Health().detail, HasSubstr("UTM-30LX"));
}

TEST_F(RealDevicesTest, TheUrdfsLimitIsReachableThoughTheUnitRoundsItToSteps) {
  // The emulated unit's last tilt step is just inside the URDF's limit; the limit still works
  // (a planner's window ends there) and takes the axis to that last step.
  PanTilt* ptu = rig_->pan_tilt();
  const double urdf_upper = rig_->model().joint(*rig_->model().FindJoint("ptu_tilt")).limits.upper;
  EXPECT_EQ(ptu->tilt_limits().upper, urdf_upper);
  ASSERT_TRUE(ptu->MoveTo(0.0, urdf_upper).ok());
  // Done is within a step: the emulated axis settles inside the last step below the limit.
  const double step = 185.1428 * M_PI / (180 * 3600);
  double pan = 0, tilt = 0;
  testing::WaitFor(
      [&] {
        emulated_->ptu().Angles(&pan, &tilt);
        return tilt > urdf_upper - step && tilt <= urdf_upper;
      },
      std::chrono::seconds(5));
  EXPECT_LE(tilt, urdf_upper);
  EXPECT_GT(tilt, urdf_upper - step);
}

TEST_F(RealDevicesTest, ASweepsLinesArePosedAtTheirOwnTimes) {
  absl::StatusOr<std::vector<ScanLine>> lines = Sweep();
  ASSERT_TRUE(lines.ok()) << lines.status();
  // 0.15 rad at 0.35 rad/s: about 0.43 s of motion at 40 Hz.
  EXPECT_GE(lines->size(), 10u);
  const int tilt = *rig_->joints().Index("ptu_tilt");
  int on_ground = 0, points = 0;
  for (size_t i = 0; i < lines->size(); ++i) {
    const ScanLine& line = (*lines)[i];
    if (i > 0) {
      EXPECT_GT(line.stamp_ns, (*lines)[i - 1].stamp_ns);
    }
    EXPECT_GE(line.joints.positions[tilt], 0.35 - 0.01);
    EXPECT_LE(line.joints.positions[tilt], 0.5 + 0.01);
    for (const Eigen::Vector3f& p : line.p_SP_S) {
      const Eigen::Vector3d p_W = line.X_WS * p.cast<double>();
      ++points;
      if (p_W.z() > -0.05) ++on_ground;  // nothing is seen below the ground.
    }
  }
  EXPECT_GT(points, 1000);
  EXPECT_GT(on_ground, points * 0.97) << on_ground << " of " << points;
  // The tilt rises through the sweep.
  EXPECT_LT(lines->front().joints.positions[tilt], lines->back().joints.positions[tilt]);
}

TEST_F(RealDevicesTest, StampsMapToTheSensorsTrueTimes) {
  ASSERT_TRUE(Sweep().ok());
  absl::StatusOr<std::vector<ScanLine>> lines = Sweep(0.5, 0.6);
  ASSERT_TRUE(lines.ok()) << lines.status();
  const std::deque<emulator::HokuyoEmulator::TrueStamp> truth = emulated_->lidar().true_stamps();
  double worst = 0;
  for (const ScanLine& line : *lines) {
    double nearest = 1e18;
    for (const auto& t : truth)
      nearest = std::min(nearest, std::abs(static_cast<double>(line.stamp_ns - t.host_ns)));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 5e6) << "worst mapping error " << worst * 1e-6 << " ms";
}

TEST_F(RealDevicesTest, ADropMidSweepIsUnavailableAndTheNextSweepReconnects) {
  emulator::HokuyoFaults faults;
  // Half a second of scans from now (the one session so far has sent scans_sent()): a 1.1 s
  // sweep is under way then.
  faults.drop_after_scans = static_cast<int>(emulated_->lidar().scans_sent()) + 20;
  emulated_->lidar().SetFaults(faults);
  const absl::Status dropped = Sweep(0.2, 0.6).status();
  EXPECT_EQ(dropped.code(), absl::StatusCode::kUnavailable) << dropped;
  EXPECT_THAT(dropped.message(), HasSubstr("lidar 'lidar'"));
  EXPECT_THAT(dropped.message(), HasSubstr("mid-sweep"));
  absl::StatusOr<std::vector<ScanLine>> again = Sweep();
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_GE(rig_->range_sensor()->Health().counters["reconnects"], 1);
}

TEST_F(RealDevicesTest, BadSumsDropLinesAndAreCounted) {
  emulator::HokuyoFaults faults;
  faults.checksum_error_rate = 0.2;
  emulated_->lidar().SetFaults(faults);
  absl::StatusOr<std::vector<ScanLine>> lines = Sweep();
  ASSERT_TRUE(lines.ok()) << lines.status();
  EXPECT_GE(lines->size(), 5u);
  const DeviceHealth health = rig_->range_sensor()->Health();
  EXPECT_GT(health.counters.at("checksum_errors"), 0);
  // A fifth of its scans lost: still usable, but not OK, and the detail says the share.
  EXPECT_EQ(health.state, DeviceHealth::State::kDegraded) << health.detail;
  EXPECT_THAT(health.detail, HasSubstr("dropped"));
}

// A lidar whose every scan fails its checksum is connected and sending, yet delivers nothing: it
// shows DOWN with the share it drops, and a sweep ends UNAVAILABLE naming it and the cause
// instead of a timeout ("sent no scan") or an empty scan.
TEST_F(RealDevicesTest, ALidarThatDropsEveryScanIsDownAndItsSweepSaysWhy) {
  emulator::HokuyoFaults faults;
  faults.checksum_error_rate = 1.0;
  emulated_->lidar().SetFaults(faults);
  ASSERT_TRUE(testing::WaitFor(
      [&] { return rig_->range_sensor()->Health().state == DeviceHealth::State::kDown; },
      std::chrono::seconds(10)))
      << rig_->range_sensor()->Health().detail;
  EXPECT_THAT(rig_->range_sensor()->Health().detail, HasSubstr("(100%)"));
  const absl::Status s = Sweep().status();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_THAT(s.message(), HasSubstr("lidar 'lidar'"));
  EXPECT_THAT(s.message(), HasSubstr("were dropped"));
}

TEST_F(RealDevicesTest, GarbageNeverCrashesTheDriver) {
  emulator::HokuyoFaults faults;
  faults.garbage_rate = 0.3;
  emulated_->lidar().SetFaults(faults);
  absl::StatusOr<std::vector<ScanLine>> lines = Sweep();
  ASSERT_TRUE(lines.ok()) << lines.status();
  EXPECT_GT(lines->size(), 3u);
  DeviceHealth health = rig_->range_sensor()->Health();
  EXPECT_GT(health.counters["protocol_errors"] + health.counters["checksum_errors"], 0);
}

TEST_F(RealDevicesTest, AStalledLidarIsDeadlineExceededWithinItsTimeout) {
  emulator::HokuyoFaults faults;
  faults.stall = true;
  emulated_->lidar().SetFaults(faults);
  const auto start = std::chrono::steady_clock::now();
  absl::Status s = Sweep(0.0, 0.7).status();
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(s.code() == absl::StatusCode::kDeadlineExceeded ||
              s.code() == absl::StatusCode::kUnavailable)
      << s;
  EXPECT_THAT(s.message(), HasSubstr("lidar 'lidar'"));
  EXPECT_LT(took, 4.0);
  emulated_->lidar().SetFaults({});
  absl::StatusOr<std::vector<ScanLine>> lines;
  testing::WaitFor([&] { return (lines = Sweep()).ok(); }, std::chrono::seconds(10),
                   std::chrono::milliseconds(50));
  EXPECT_TRUE(lines.ok()) << lines.status();
}

TEST_F(RealDevicesTest, ASensorErrorStatusIsNamed) {
  emulator::HokuyoFaults faults;
  faults.error_status = "50";
  emulated_->lidar().SetFaults(faults);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  absl::Status s = Sweep().status();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_THAT(s.message(), HasSubstr("status 50 (hardware trouble")) << s;
  EXPECT_EQ(rig_->range_sensor()->Health().state, DeviceHealth::State::kDegraded);
}

TEST_F(RealDevicesTest, ThePtuRefusingAPositionIsInvalidArgumentNamingTheJoint) {
  emulator::PtuFaults faults;
  faults.limit_margin_steps = 50;  // the unit enforces tighter limits than it reports.
  emulated_->ptu().SetFaults(faults);
  const double near_limit = rig_->pan_tilt()->tilt_limits().upper - 0.01;
  absl::StatusOr<double> moved = rig_->pan_tilt()->MoveTo(0.0, near_limit);
  EXPECT_EQ(moved.status().code(), absl::StatusCode::kInvalidArgument) << moved.status();
  EXPECT_THAT(moved.status().message(), HasSubstr("joint 'ptu_tilt'"));
  EXPECT_THAT(moved.status().message(), HasSubstr("Maximum allowable Tilt position"));
  EXPECT_TRUE(rig_->pan_tilt()->MoveTo(0.0, 0.2).ok());
}

TEST_F(RealDevicesTest, StopHaltsThePtuWithinAControlPeriod) {
  PanTilt* ptu = rig_->pan_tilt();
  ASSERT_TRUE(ptu->MoveTo(-1.0, 0.3).ok());
  std::thread stopper([&] {
    // Once the unit is on its way (its emulator's pan has left the start), Stop.
    testing::WaitFor([&] {
      double pan = 0, tilt = 0;
      emulated_->ptu().Angles(&pan, &tilt);
      return pan > -0.9;
    });
    rig_->gate().Stop("test");
  });
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<double> moved = ptu->MoveTo(1.0, 0.3);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stopper.join();
  EXPECT_EQ(moved.status().code(), absl::StatusCode::kAborted) << moved.status();
  EXPECT_LT(took, 0.3 + 0.3);  // one 20 ms period and the halt, with room for a loaded machine.
  double pan = 0, tilt = 0;
  emulated_->ptu().Angles(&pan, &tilt);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  double later = 0;
  emulated_->ptu().Angles(&later, &tilt);
  EXPECT_NEAR(pan, later, 1e-9) << "the unit kept moving after Stop";
  EXPECT_LT(pan, 0.9);
  rig_->gate().Resume();
}

TEST_F(RealDevicesTest, AnIdlePtuThatGoesAwayShowsDownWithoutACommand) {
  EXPECT_EQ(rig_->pan_tilt()->Health().state, DeviceHealth::State::kOk);
  emulator::PtuFaults faults;
  faults.drop_after_commands = 0;  // the idle poll's next query finds the connection gone.
  emulated_->ptu().SetFaults(faults);
  DeviceHealth health;
  testing::WaitFor([&] {
    health = rig_->pan_tilt()->Health();
    return health.state != DeviceHealth::State::kOk;
  });
  EXPECT_EQ(health.state, DeviceHealth::State::kDown) << health.detail;
  // The drop was once: a later poll reconnects, still without a command.
  testing::WaitFor([&] {
    health = rig_->pan_tilt()->Health();
    return health.state == DeviceHealth::State::kOk;
  });
  EXPECT_EQ(health.state, DeviceHealth::State::kOk) << health.detail;
  EXPECT_GE(health.counters["reconnects"], 1);
}

TEST_F(RealDevicesTest, ADroppedPtuReconnectsOnTheNextCommand) {
  emulator::PtuFaults faults;
  faults.drop_after_commands = 2;
  emulated_->ptu().SetFaults(faults);
  absl::Status first = rig_->pan_tilt()->MoveTo(0.2, 0.3).status();
  EXPECT_EQ(first.code(), absl::StatusCode::kUnavailable) << first;
  EXPECT_THAT(first.message(), HasSubstr("pan-tilt unit 'ptu'"));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // past the first backoff.
  EXPECT_TRUE(rig_->pan_tilt()->MoveTo(0.2, 0.3).ok());
}

TEST(SerialDevices, TheDriversSpeakOverPseudoTerminals) {
  // The same emulators served on serial lines: the drivers' termios path, as a URG-04LX on
  // /dev/ttyACM0 or a PTU-D46 on RS-232 would be reached.
  absl::StatusOr<std::unique_ptr<EmulatedRig>> emulated = EmulatedRig::Start();
  ASSERT_TRUE(emulated.ok()) << emulated.status();
  EmulatedRig* devices = emulated->get();
  auto ptu_line = emulator::EmulatorServer::OpenPty(
      [devices](int fd, const std::atomic<bool>& stop) { devices->ptu().Serve(fd, stop); });
  auto lidar_line = emulator::EmulatorServer::OpenPty(
      [devices](int fd, const std::atomic<bool>& stop) { devices->lidar().Serve(fd, stop); });
  ASSERT_TRUE(ptu_line.ok()) << ptu_line.status();
  ASSERT_TRUE(lidar_line.ok()) << lidar_line.status();
  absl::StatusOr<std::unique_ptr<Rig>> rig =
      BuildRig(YAML::Load("time_scale: 1\n"
                          "pan_tilt: {driver: flir_ptu, device: " +
                          (*ptu_line)->pty_path() +
                          ", baud: 9600, pan_joint: ptu_pan, tilt_joint: ptu_tilt}\n"
                          "range_sensor: {driver: hokuyo_scip2, device: " +
                          (*lidar_line)->pty_path() + ", frame_id: lidar_link}\n"),
               "");
  ASSERT_TRUE(rig.ok()) << rig.status();
  EXPECT_THAT((*rig)->pan_tilt()->Health().detail, HasSubstr("serial /dev/pts/"));
  ASSERT_TRUE((*rig)->pan_tilt()->MoveTo(0.1, 0.3).ok());
  std::vector<ScanLine> lines;
  absl::StatusOr<double> swept = (*rig)->range_sensor()->Sweep({0.1, 0.3, 0.4}, [&](ScanLine line) {
    lines.push_back(std::move(line));
    return true;
  });
  ASSERT_TRUE(swept.ok()) << swept.status();
  EXPECT_GE(lines.size(), 5u);
  EXPECT_THAT((*rig)->range_sensor()->Health().detail, HasSubstr("UTM-30LX"));
  rig->reset();  // the drivers close their lines before the emulators stop serving them.
}

TEST(RealDeviceConfig, MistakesNameTheKey) {
  const auto error = [](const std::string& yaml) {
    absl::StatusOr<std::unique_ptr<Rig>> rig = BuildRig(YAML::Load(yaml), "");
    return std::string(rig.status().message());
  };
  EXPECT_THAT(error("time_scale: 1\npan_tilt: {driver: flir_ptu, pan_joint: ptu_pan, tilt_joint: "
                    "ptu_tilt, port: 70000}"),
              HasSubstr("hardware_gateway.pan_tilt.port"));
  EXPECT_THAT(error("time_scale: 1\npan_tilt: {driver: flir_ptu, pan_joint: ptu_pan, tilt_joint: "
                    "ptu_tilt, device: /dev/null, baud: 1234}"),
              HasSubstr("hardware_gateway.pan_tilt.baud"));
  EXPECT_THAT(error("time_scale: 0\nrange_sensor: {driver: hokuyo_scip2, frame_id: lidar_link}"),
              HasSubstr("real time"));
}

class OpenCvCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("opencv_camera_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    cv::VideoWriter writer((dir_ / "clip.avi").string(), cv::CAP_OPENCV_MJPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, cv::Size(64, 48));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 10; ++i) {
      cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(20 * i, 100, 200));
      writer.write(frame);
    }
    writer.release();
    std::ofstream(dir_ / "clip.yaml")
        << "image_width: 64\nimage_height: 48\ncamera_name: clip\n"
           "camera_matrix: {rows: 3, cols: 3, data: [50, 0, 32, 0, 50, 24, 0, 0, 1]}\n"
           "distortion_model: plumb_bob\n"
           "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<Rig> Build(const std::string& camera) {
    absl::StatusOr<std::unique_ptr<Rig>> rig =
        BuildRig(YAML::Load("time_scale: 1\ncameras: [" + camera + "]"), dir_.string());
    EXPECT_TRUE(rig.ok()) << rig.status();
    return rig.ok() ? *std::move(rig) : nullptr;
  }

  std::filesystem::path dir_;
};

TEST_F(OpenCvCameraTest, AVideoFileLoopsWithFreshStampsAndGetFrameNeverWaits) {
  std::unique_ptr<Rig> rig = Build(
      "{id: clip, driver: opencv_camera, frame_id: mast_camera_optical_frame, source: clip.avi,"
      " loop: true, camera_info_file: clip.yaml, rate_hz: 50}");
  ASSERT_NE(rig, nullptr);
  Camera* camera = rig->cameras().front().get();
  absl::StatusOr<CameraImage> image;
  testing::WaitFor([&] { return (image = camera->Capture()).ok(); }, std::chrono::seconds(5));
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 64);
  int64_t last = image->stamp_ns;
  // 10 frames at 50 Hz is 0.2 s: 0.5 s of captures crosses the loop.
  for (int i = 0; i < 10; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<CameraImage> next = camera->Capture();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              0.05);
    ASSERT_TRUE(next.ok()) << next.status();
    EXPECT_GT(next->stamp_ns, last);
    last = next->stamp_ns;
  }
  EXPECT_GT(camera->Health().rate_hz, 20);
}

TEST_F(OpenCvCameraTest, AFileThatEndsIsUnavailableNamingTheCamera) {
  std::unique_ptr<Rig> rig = Build(
      "{id: clip, driver: opencv_camera, frame_id: mast_camera_optical_frame, source: clip.avi,"
      " camera_info_file: clip.yaml, rate_hz: 100, timeout_s: 0.2}");
  ASSERT_NE(rig, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  absl::StatusOr<CameraImage> image = rig->cameras().front()->Capture();
  EXPECT_EQ(image.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(image.status().message(), HasSubstr("camera 'clip'"));
}

TEST_F(OpenCvCameraTest, AMissingCalibrationIsRefused) {
  absl::StatusOr<std::unique_ptr<Rig>> rig =
      BuildRig(YAML::Load("time_scale: 1\ncameras: [{id: c, driver: opencv_camera, frame_id: "
                          "mast_camera_optical_frame, source: /dev/video9}]"),
               dir_.string());
  EXPECT_THAT(std::string(rig.status().message()), HasSubstr("camera_info_file"));
}

}  // namespace
}  // namespace designate::hardware
