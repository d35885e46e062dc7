// One suite per device interface (Camera, RangeSensor, PanTilt, Manipulator), run against every
// driver a rig can have: the simulated rig, replayed recordings, and the real drivers (the lidar
// and PTU on their wire-protocol emulators, opencv_camera on a video file). Each checks what
// devices.h promises: monotonic stamps, lines posed at their own time, limits honoured, Stop
// within a control period, errors that name the device, one motion at a time, and (for devices
// that can lose their connection) recovery after a drop. Everything runs in real time, so Stop
// is measured in wall time.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "hardware_gateway/emulators/emulated_rig.h"
#include "hardware_gateway/rig.h"
#include "tests/support/wait.h"

namespace designate::hardware {
namespace {

using ::testing::HasSubstr;
using Steady = std::chrono::steady_clock;

double SecondsSince(Steady::time_point start) {
  return std::chrono::duration<double>(Steady::now() - start).count();
}

/// A rig of one kind of driver, with what it needs kept alive beside it.
struct Fixture {
  std::unique_ptr<emulator::EmulatedRig> emulated;  // the real drivers' devices.
  std::unique_ptr<Rig> rig;
  /// Makes the devices drop their connection once; empty for devices that have none.
  std::function<void()> drop;
};

struct RigCase {
  std::string name;
  std::function<absl::StatusOr<Fixture>()> make;
};
// gtest (and ctest's list) print a case by its name, not as bytes.
void PrintTo(const RigCase& c, std::ostream* os) { *os << c.name; }

absl::StatusOr<Fixture> Build(const std::string& yaml, const std::string& base_dir = "") {
  Fixture f;
  absl::StatusOr<std::unique_ptr<Rig>> rig = BuildRig(YAML::Load(yaml), base_dir);
  if (!rig.ok()) return rig.status();
  f.rig = *std::move(rig);
  return f;
}

/// This process's folder for its recording. ctest runs each test in a process of its own, many
/// at once: in a folder they shared, one test rewriting the files while another's rig read them
/// could hand that rig a half-written file.
std::string RecordingDir() {
  return ::testing::TempDir() + "/conformance_replay_" + std::to_string(getpid());
}

/// A small recording: one PNG frame with its camera_info, a ten-frame video, and a three-point
/// cloud.
std::string WriteRecording() {
  const std::string dir = RecordingDir();
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/frame.png", cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 120, 200)));
  std::ofstream(dir + "/frame.yaml")
      << "image_width: 64\nimage_height: 48\ncamera_name: frame\n"
         "camera_matrix: {rows: 3, cols: 3, data: [50, 0, 32, 0, 50, 24, 0, 0, 1]}\n"
         "distortion_model: plumb_bob\n"
         "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n";
  cv::VideoWriter video(dir + "/clip.avi", cv::CAP_OPENCV_MJPEG,
                        cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, cv::Size(64, 48));
  for (int i = 0; i < 10; ++i) video.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(20 * i, 90, 160)));
  video.release();
  std::ofstream(dir + "/cloud.pcd")
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 0 2\n0 1 2\n-1 0 2\n";
  return dir;
}

std::vector<RigCase> Cases() {
  return {
      {"sim", [] { return Build("time_scale: 1"); }},
      {"replay",
       [] {
         const std::string dir = WriteRecording();
         return Build(
             "time_scale: 1\n"
             "cameras: [{id: recorded, driver: replay, frame_id: chassis_camera_optical_frame,"
             " image_file: frame.png, camera_info_file: frame.yaml}]\n"
             "range_sensor: {id: recorded_cloud, driver: replay, frame_id: cloud_frame,"
             " pcd_file: cloud.pcd, pose_frame: base_link, xyz: [0.1, 0, 1.0]}\n",
             dir);
       }},
      {"real_on_emulators",
       []() -> absl::StatusOr<Fixture> {
         absl::StatusOr<std::unique_ptr<emulator::EmulatedRig>> emulated =
             emulator::EmulatedRig::Start();
         if (!emulated.ok()) return emulated.status();
         // The lidar and PTU on their emulators, a video camera on a looping file.
         const std::string dir = WriteRecording();
         absl::StatusOr<Fixture> f = Build(
             (*emulated)->GatewaySection() +
                 "cameras: [{id: video, driver: opencv_camera, frame_id: mast_camera_optical_frame,"
                 " source: clip.avi, loop: true, camera_info_file: frame.yaml, rate_hz: 30}]\n",
             dir);
         if (!f.ok()) return f.status();
         emulator::EmulatedRig* devices = emulated->get();
         f->drop = [devices] {
           emulator::HokuyoFaults lidar;
           lidar.drop_after_scans = 0;  // the next scan of the session.
           devices->lidar().SetFaults(lidar);
           emulator::PtuFaults ptu;
           ptu.drop_after_commands = 0;
           devices->ptu().SetFaults(ptu);
         };
         f->emulated = *std::move(emulated);
         return f;
       }},
  };
}

class ConformanceTest : public ::testing::TestWithParam<RigCase> {
 protected:
  void SetUp() override {
    absl::StatusOr<Fixture> f = GetParam().make();
    ASSERT_TRUE(f.ok()) << f.status();
    f_ = *std::move(f);
  }
  void TearDown() override {
    if (f_.rig) f_.rig->gate().Resume();
    f_.drop = nullptr;
    f_.rig.reset();  // its drivers close the recording's files, and leave the emulators first.
    f_.emulated.reset();
    std::filesystem::remove_all(RecordingDir());
  }
  Rig& rig() { return *f_.rig; }

  /// A short sweep of `sensor`: its default window, a swept one cut to 0.15 rad of tilt.
  absl::StatusOr<std::vector<ScanLine>> ShortSweep(RangeSensor& sensor) {
    SweepWindow window = sensor.DefaultWindow();
    if (sensor.kind() == geometry::SensorKind::kSwept2d)
      window.tilt_max = std::min(window.tilt_max, window.tilt_min + 0.15);
    std::vector<ScanLine> lines;
    absl::StatusOr<double> took = sensor.Sweep(window, [&](ScanLine line) {
      lines.push_back(std::move(line));
      return true;
    });
    if (!took.ok()) return took.status();
    return lines;
  }

  Fixture f_;
};

TEST_P(ConformanceTest, CamerasDeliverCalibratedFramesWithStampsThatNeverGoBack) {
  ASSERT_FALSE(rig().cameras().empty());
  for (const auto& camera : rig().cameras()) {
    EXPECT_TRUE(rig().model().HasLink(camera->frame_id())) << camera->id();
    absl::StatusOr<CameraImage> first = camera->Capture();
    testing::WaitFor(  // a real camera's first frame may be coming.
        [&] { return (first = camera->Capture()).ok(); }, std::chrono::seconds(5));
    ASSERT_TRUE(first.ok()) << camera->id() << ": " << first.status();
    EXPECT_EQ(first->width, camera->calibration().width) << camera->id();
    EXPECT_EQ(first->height, camera->calibration().height) << camera->id();
    EXPECT_FALSE(first->jpeg.empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    absl::StatusOr<CameraImage> second = camera->Capture();
    ASSERT_TRUE(second.ok()) << second.status();
    EXPECT_GE(second->stamp_ns, first->stamp_ns) << camera->id();
    EXPECT_NE(camera->Health().state, DeviceHealth::State::kDown) << camera->id();
  }
}

TEST_P(ConformanceTest, SweepLinesAreInOrderAndPosedAtTheirOwnTime) {
  for (const auto& sensor : rig().range_sensors()) {
    absl::StatusOr<std::vector<ScanLine>> lines = ShortSweep(*sensor);
    ASSERT_TRUE(lines.ok()) << sensor->id() << ": " << lines.status();
    ASSERT_FALSE(lines->empty()) << sensor->id();
    const int mount = *rig().model().FindLink(sensor->mount_link());
    for (size_t i = 0; i < lines->size(); ++i) {
      const ScanLine& line = (*lines)[i];
      if (i > 0) {
        EXPECT_GE(line.stamp_ns, (*lines)[i - 1].stamp_ns) << sensor->id() << " line " << i;
      }
      // The pose is the sensor's at the joints the line carries: the joints of its time.
      const Eigen::Isometry3d X_WS =
          rig().model().CalcLinkPose(mount, line.joints.positions) * sensor->X_LS();
      EXPECT_TRUE(line.X_WS.isApprox(X_WS, 1e-9)) << sensor->id() << " line " << i;
    }
    if (sensor->kind() == geometry::SensorKind::kSwept2d) {
      const int tilt = *rig().joints().Index(rig().pan_tilt()->tilt_joint());
      EXPECT_LT(lines->front().joints.positions[tilt], lines->back().joints.positions[tilt])
          << sensor->id() << ": the tilt rises through a sweep";
    }
  }
}

TEST_P(ConformanceTest, OneSweepAtATimeAndTheRefusalNamesTheSensor) {
  for (const auto& sensor : rig().range_sensors()) {
    absl::Status second = absl::UnknownError("no line came");
    absl::StatusOr<double> first = sensor->Sweep(sensor->DefaultWindow(), [&](ScanLine) {
      if (second.code() == absl::StatusCode::kUnknown) {
        second = sensor->Sweep(sensor->DefaultWindow(), [](ScanLine) { return true; }).status();
      }
      return false;  // one line is enough.
    });
    EXPECT_EQ(first.status().code(), absl::StatusCode::kCancelled) << first.status();
    EXPECT_EQ(second.code(), absl::StatusCode::kAborted) << second;
    EXPECT_THAT(std::string(second.message()), HasSubstr(sensor->id()));
  }
}

TEST_P(ConformanceTest, ThePanTiltUnitHonoursItsLimitsAndNamesTheJoint) {
  PanTilt* ptu = rig().pan_tilt();
  ASSERT_NE(ptu, nullptr);
  const PanTiltState before = ptu->State();
  absl::StatusOr<double> beyond = ptu->MoveTo(before.pan, ptu->tilt_limits().upper + 0.1);
  EXPECT_EQ(beyond.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(beyond.status().message()), HasSubstr(ptu->tilt_joint()));
  EXPECT_NEAR(ptu->State().tilt, before.tilt, 1e-6) << "a refused move moved";
  const double target =
      std::clamp(before.tilt + 0.1, ptu->tilt_limits().lower, ptu->tilt_limits().upper);
  ASSERT_TRUE(ptu->MoveTo(before.pan, target).ok());
  // MoveTo returns once the target is reached; a unit may report its last state a step later.
  EXPECT_TRUE(testing::WaitFor([&] { return !ptu->State().moving; }, std::chrono::seconds(5)));
  EXPECT_NEAR(ptu->State().tilt, target, 0.005);
}

TEST_P(ConformanceTest, StopHaltsThePanTiltUnitWithinAControlPeriod) {
  PanTilt* ptu = rig().pan_tilt();
  ASSERT_NE(ptu, nullptr);
  const robot_model::JointLimits pan = ptu->pan_limits();
  ASSERT_TRUE(ptu->MoveTo(pan.lower + 0.05, ptu->State().tilt).ok());
  absl::StatusOr<double> moved;
  Steady::time_point stopped_at;
  const double start_pan = ptu->State().pan;
  std::thread mover([&] { moved = ptu->MoveTo(pan.upper - 0.05, ptu->State().tilt); });
  // Under way: the pan has left where it started (every driver reports its position; not every
  // one a moving flag while it goes).
  EXPECT_TRUE(testing::WaitFor([&] { return ptu->State().pan > start_pan + 0.02; }))
      << "the move never began";
  stopped_at = Steady::now();
  rig().gate().Stop("conformance");
  mover.join();
  const double after_stop = SecondsSince(stopped_at);
  EXPECT_EQ(moved.status().code(), absl::StatusCode::kAborted) << moved.status();
  EXPECT_THAT(std::string(moved.status().message()), HasSubstr(ptu->id()));
  // One control period (10 to 20 ms) and the halt's round trip, on a loaded machine.
  EXPECT_LT(after_stop, 0.25);
  const double pan_then = ptu->State().pan;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(ptu->State().pan, pan_then, 1e-6) << "it kept moving after Stop";
  EXPECT_LT(pan_then, pan.upper - 0.1);
}

TEST_P(ConformanceTest, TheArmRefusesWhatItCannotRunNamingTheJoint) {
  Manipulator* arm = rig().arm();
  ASSERT_NE(arm, nullptr);
  const JointSnapshot now = rig().joints().Get();
  const std::string& joint = arm->joint_names().front();
  const double q = now.positions[*rig().joints().Index(joint)];
  const robot_model::JointLimits limits =
      rig().model().joint(*rig().model().FindJoint(joint)).limits;
  ArmTrajectory beyond{{joint}, {1.0}, {Eigen::VectorXd::Constant(1, limits.upper + 0.5)}};
  absl::Status refused = arm->Execute(beyond, [](const ArmProgress&) { return true; });
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << refused;
  EXPECT_THAT(std::string(refused.message()), HasSubstr(joint));
  EXPECT_EQ(rig().joints().Get().positions[*rig().joints().Index(joint)], q);
}

TEST_P(ConformanceTest, StopHaltsTheArmWithinAControlPeriodAndOneTrajectoryRunsAtATime) {
  Manipulator* arm = rig().arm();
  ASSERT_NE(arm, nullptr);
  const std::string& joint = arm->joint_names().front();
  const int index = *rig().joints().Index(joint);
  const double q = rig().joints().Get().positions[index];
  const robot_model::JointLimits limits =
      rig().model().joint(*rig().model().FindJoint(joint)).limits;
  const double target = q + 0.3 <= limits.upper ? q + 0.3 : q - 0.3;
  ArmTrajectory slow{{joint}, {3.0}, {Eigen::VectorXd::Constant(1, target)}};
  absl::Status executed;
  std::thread mover(
      [&] { executed = arm->Execute(slow, [](const ArmProgress&) { return true; }); });
  EXPECT_TRUE(testing::WaitFor([&] { return arm->moving(); })) << "the first move never began";
  absl::Status second = arm->Execute(slow, [](const ArmProgress&) { return true; });
  EXPECT_EQ(second.code(), absl::StatusCode::kAborted) << second;
  EXPECT_THAT(std::string(second.message()), HasSubstr(arm->id()));
  const Steady::time_point stopped_at = Steady::now();
  rig().gate().Stop("conformance");
  mover.join();
  EXPECT_LT(SecondsSince(stopped_at), arm->control_period_s() + 0.2);
  EXPECT_EQ(executed.code(), absl::StatusCode::kAborted) << executed;
  EXPECT_FALSE(arm->moving());
}

TEST_P(ConformanceTest, DevicesThatCanDropReconnectWithoutARestart) {
  if (!f_.drop) GTEST_SKIP() << GetParam().name << " devices have no connection to lose";
  RangeSensor* sensor = rig().range_sensor();
  ASSERT_TRUE(ShortSweep(*sensor).ok());
  f_.drop();
  absl::Status lost = ShortSweep(*sensor).status();
  absl::Status ptu_lost = rig().pan_tilt()->MoveTo(0.0, 0.3).status();
  EXPECT_FALSE(lost.ok() && ptu_lost.ok()) << "nothing noticed the drop";
  for (const absl::Status& s : {lost, ptu_lost}) {
    if (!s.ok()) {
      EXPECT_TRUE(s.code() == absl::StatusCode::kUnavailable ||
                  s.code() == absl::StatusCode::kDeadlineExceeded)
          << s;
    }
  }
  absl::StatusOr<std::vector<ScanLine>> again;
  for (int i = 0; i < 10 && !again.ok(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    again = ShortSweep(*sensor);
  }
  EXPECT_TRUE(again.ok()) << again.status();
}

INSTANTIATE_TEST_SUITE_P(Drivers, ConformanceTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<RigCase>& param) {
                           return param.param.name;
                         });

}  // namespace
}  // namespace designate::hardware
