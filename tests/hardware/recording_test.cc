// Recorded sequences (hardware_gateway/replay/recording.h) and their drivers: an organised colour
// PCD is a camera and a 3D frame at once, PCD folders and TUM folders play at their stamps, and a
// scan asked for at a camera frame's stamp gets that frame's cloud.
#include "hardware_gateway/replay/recording.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "libs/camera/camera_info_yaml.h"
#include "libs/camera/image_codec_cv.h"
#include "tests/hardware/rig_fixture.h"

namespace designate::hardware {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 64, kHeight = 48;
constexpr double kFx = 60.0, kFy = 58.0, kCx = 31.5, kCy = 24.25;

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/recording_test_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A camera kWidth x kHeight looking at a wall `depth_m` ahead (every tenth pixel without a
/// return); each pixel's colour encodes its column and row.
std::vector<Eigen::Vector3f> Wall(double depth_m) {
  std::vector<Eigen::Vector3f> points;
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 0; col < kWidth; ++col) {
      const float z = static_cast<float>(depth_m);
      points.emplace_back((row * kWidth + col) % 10 == 3
                              ? Eigen::Vector3f::Constant(NAN)
                              : Eigen::Vector3f((col - kCx) / kFx * z, (row - kCy) / kFy * z, z));
    }
  }
  return points;
}

/// `colour_field`: "rgb F" (PCL's float packing) or "rgba U" (OpenNI's unsigned one).
void WriteColourPcd(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                    const std::string& colour_field = "rgb F") {
  const std::string name = colour_field.substr(0, colour_field.find(' '));
  const std::string type = colour_field.substr(colour_field.find(' ') + 1);
  std::ofstream out(path, std::ios::binary);
  out << "VERSION 0.7\nFIELDS x y z " << name << "\nSIZE 4 4 4 4\nTYPE F F F " << type
      << "\nCOUNT 1 1 1 1\nWIDTH " << kWidth << "\nHEIGHT " << kHeight
      << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA binary\n";
  for (size_t i = 0; i < points.size(); ++i) {
    out.write(reinterpret_cast<const char*>(points[i].data()), 12);
    const uint32_t rgb = (static_cast<uint32_t>(4 * (i % kWidth)) << 16) |
                         (static_cast<uint32_t>(5 * (i / kWidth)) << 8) | 200u;
    float packed;
    std::memcpy(&packed, &rgb, 4);
    out.write(reinterpret_cast<const char*>(&packed), 4);
  }
}

camera::NamedCalibration Calibration(int width = kWidth, int height = kHeight) {
  camera::NamedCalibration c;
  c.camera_name = "recorded";
  c.calibration.width = width;
  c.calibration.height = height;
  c.calibration.K = {kFx, 0, kCx, 0, kFy, kCy, 0, 0, 1};
  c.calibration.D = {0, 0, 0, 0, 0};
  return c;
}

/// The built-in robot with a recording camera and 3D sensor at a frame added by a static
/// transform (no URDF edit), replaying `recording` with `extra` keys.
std::string RecordingRig(const std::string& recording, const std::string& extra = "") {
  return "robot: {arm_tip_link: arm_end_effector, static_transforms: [{parent: base_link, child: "
         "rec_optical, xyz: [0.2, 0, 1.2], rpy: [-2.0, 0, -1.5708]}]}\n"
         "cameras: [{id: rec, driver: recording, frame_id: rec_optical, recording: " +
         recording + extra +
         "}]\nrange_sensor: {id: rec_depth, driver: recording, frame_id: "
         "rec_optical, recording: " +
         recording + extra + "}\n";
}

std::vector<Eigen::Vector3f> ScanAt(Rig& rig, int64_t not_before_ns, int64_t* stamp_ns = nullptr) {
  std::vector<Eigen::Vector3f> points;
  SweepWindow window;
  window.not_before_ns = not_before_ns;
  absl::StatusOr<double> done = rig.range_sensor()->Sweep(window, [&](ScanLine line) {
    if (stamp_ns) *stamp_ns = line.stamp_ns;
    points.insert(points.end(), line.p_SP_S.begin(), line.p_SP_S.end());
    return true;
  });
  EXPECT_TRUE(done.ok()) << done.status();
  return points;
}

TEST(FitPinholeTest, RecoversTheIntrinsicsOfAnyOrganisedCloud) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> focal(200, 900), depth(0.4, 6.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int width = 80 + trial * 7, height = 60 + trial * 5;
    const double fx = focal(rng), fy = focal(rng), cx = width * 0.47, cy = height * 0.53;
    std::vector<Eigen::Vector3f> points;
    for (int row = 0; row < height; ++row) {
      for (int col = 0; col < width; ++col) {
        // Float storage of the points leaves far less than 1e-3 px of residual.
        const double z = depth(rng);
        points.emplace_back((col - cx) / fx * z, (row - cy) / fy * z, z);
      }
    }
    absl::StatusOr<camera::CameraCalibration> fit = FitPinhole(points, width, height);
    ASSERT_TRUE(fit.ok()) << fit.status();
    EXPECT_NEAR(fit->K[0], fx, 1e-3 * fx);
    EXPECT_NEAR(fit->K[4], fy, 1e-3 * fy);
    EXPECT_NEAR(fit->K[2], cx, 0.05);
    EXPECT_NEAR(fit->K[5], cy, 0.05);
  }
}

TEST(FitPinholeTest, RefusesACloudThatNoCameraTook) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> any(-2, 2);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < kWidth * kHeight; ++i)
    points.emplace_back(any(rng), any(rng), 1 + any(rng) / 4);
  absl::Status status = FitPinhole(points, kWidth, kHeight).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("camera_info_file"));
  std::vector<Eigen::Vector3f> empty(kWidth * kHeight, Eigen::Vector3f::Constant(NAN));
  EXPECT_THAT(std::string(FitPinhole(empty, kWidth, kHeight).status().message()),
              HasSubstr("only 0 valid points"));
}

TEST(RecordingTest, AnOrganisedColourPcdIsACameraAndA3dFrame) {
  const std::string dir = Dir("single");
  WriteColourPcd(dir + "/scene.pcd", Wall(1.5));
  std::unique_ptr<Rig> rig = testing::MakeRig(RecordingRig(dir + "/scene.pcd"));
  ASSERT_NE(rig, nullptr);
  Camera* camera = *rig->FindCamera("rec");
  // No camera_info: fitted from the points.
  EXPECT_EQ(camera->calibration().width, kWidth);
  EXPECT_NEAR(camera->calibration().K[0], kFx, 1e-3);
  EXPECT_NEAR(camera->calibration().K[5], kCy, 1e-3);
  absl::StatusOr<CameraImage> image = camera->Capture();
  ASSERT_TRUE(image.ok()) << image.status();
  const cv::Mat bgr = camera::DecodeImage(image->jpeg);
  ASSERT_EQ(bgr.cols, kWidth);
  const cv::Vec3b pixel = bgr.at<cv::Vec3b>(20, 40);  // JPEG: within a few levels.
  EXPECT_NEAR(pixel[2], 4 * 40, 12);
  EXPECT_NEAR(pixel[1], 5 * 20, 12);
  EXPECT_NEAR(pixel[0], 200, 12);
  const std::vector<Eigen::Vector3f> points = ScanAt(*rig, image->stamp_ns);
  EXPECT_EQ(points.size(), static_cast<size_t>(kWidth * kHeight - kWidth * kHeight / 10));
  EXPECT_FLOAT_EQ(points.front().z(), 1.5f);
  // The static transform's child is a link every service sees in the published URDF.
  EXPECT_THAT(rig->description().urdf, HasSubstr("<link name=\"rec_optical\"/>"));
  EXPECT_TRUE(rig->model().HasLink("rec_optical"));
  EXPECT_EQ(rig->range_sensor()->kind(), geometry::SensorKind::kFixed3d);
  // OpenNI's unsigned rgba field reads the same.
  WriteColourPcd(dir + "/rgba.pcd", Wall(1.5), "rgba U");
  std::unique_ptr<Rig> rgba = testing::MakeRig(RecordingRig(dir + "/rgba.pcd"));
  ASSERT_NE(rgba, nullptr);
  const cv::Mat rgba_bgr = camera::DecodeImage((*rgba->FindCamera("rec"))->Capture()->jpeg);
  EXPECT_NEAR(rgba_bgr.at<cv::Vec3b>(20, 40)[2], 4 * 40, 12);
  EXPECT_NEAR(rgba_bgr.at<cv::Vec3b>(20, 40)[0], 200, 12);
  EXPECT_TRUE(rig->range_sensor()->view().Contains(Eigen::Vector3d(0, 0, 1.5)));
  EXPECT_TRUE(rig->range_sensor()->view().Contains(Eigen::Vector3d(0, 0, 2.6)));  // behind it.
  EXPECT_FALSE(
      rig->range_sensor()->view().Contains(Eigen::Vector3d(0, 0, 2.9)));  // corner 1.79 m: 2.74 m.
  EXPECT_FALSE(rig->range_sensor()->view().Contains(Eigen::Vector3d(1.5, 0, 0.1)));
}

TEST(RecordingTest, AClickOnFrameKIsAnsweredFromCloudK) {
  const std::string dir = Dir("folder");
  // Three frames half a second apart, each a wall at its own depth.
  WriteColourPcd(dir + "/100.0.pcd", Wall(1.0));
  WriteColourPcd(dir + "/100.5.pcd", Wall(2.0));
  WriteColourPcd(dir + "/101.0.pcd", Wall(3.0));
  std::unique_ptr<Rig> rig = testing::MakeRig(RecordingRig(dir));
  ASSERT_NE(rig, nullptr);
  Camera* camera = *rig->FindCamera("rec");
  EXPECT_NEAR(camera->rate_hz(), 2.0, 1e-9);
  std::vector<CameraImage> shown;
  for (int i = 0; i < 7; ++i) {
    absl::StatusOr<CameraImage> image = camera->Capture();
    ASSERT_TRUE(image.ok());
    shown.push_back(*image);
    rig->clock().Advance(0.5);
  }
  // Frames play at their stamps and loop: the stamps are 0.5 s apart.
  for (size_t i = 1; i < shown.size(); ++i)
    EXPECT_NEAR((shown[i].stamp_ns - shown[i - 1].stamp_ns) * 1e-9, 0.5, 1e-6);
  for (size_t i = 0; i < shown.size(); ++i) {
    int64_t stamp = 0;
    const std::vector<Eigen::Vector3f> cloud = ScanAt(*rig, shown[i].stamp_ns, &stamp);
    ASSERT_FALSE(cloud.empty());
    EXPECT_FLOAT_EQ(cloud.front().z(), 1.0f + (i % 3)) << "frame " << i;
    EXPECT_EQ(stamp, shown[i].stamp_ns);
  }
  // With no stamp, the next frame to start: a later one, after waiting for it.
  const int64_t before = rig->clock().NowNs();
  int64_t stamp = 0;
  ScanAt(*rig, 0, &stamp);
  EXPECT_GE(stamp, before);
  SweepWindow far;
  far.not_before_ns = before + 60'000'000'000;
  absl::Status ahead = rig->range_sensor()->Sweep(far, [](ScanLine) { return true; }).status();
  EXPECT_EQ(ahead.code(), absl::StatusCode::kInvalidArgument);
}

void WriteTum(const std::string& dir, int frames, int depth_width = kWidth) {
  fs::create_directories(dir + "/rgb");
  fs::create_directories(dir + "/depth");
  std::ofstream rgb_list(dir + "/rgb.txt"), depth_list(dir + "/depth.txt");
  rgb_list << "# colour images\n# timestamp filename\n";
  depth_list << "# depth maps\n";
  for (int k = 0; k < frames; ++k) {
    const double t = 1305031102.175304 + k / 30.0;
    cv::Mat colour(kHeight, kWidth, CV_8UC3, cv::Scalar(10 * k, 100, 50));
    cv::Mat depth(kHeight, depth_width, CV_16UC1, cv::Scalar(5000 * (1 + k)));  // (1 + k) m.
    depth.at<uint16_t>(0, 0) = 0;                                               // no return.
    const std::string c = "rgb/" + std::to_string(k) + ".png",
                      d = "depth/" + std::to_string(k) + ".png";
    cv::imwrite(dir + "/" + c, colour);
    cv::imwrite(dir + "/" + d, depth);
    rgb_list << std::fixed << t + 0.004 << " " << c << "\n";
    depth_list << std::fixed << t << " " << d << "\n";
  }
  std::ofstream(dir + "/camera.yaml") << camera::FormatCameraInfoYaml(Calibration());
}

TEST(RecordingTest, ATumFolderPlaysItsDepthWithTheNearestColour) {
  const std::string dir = Dir("tum");
  WriteTum(dir, 3);
  absl::StatusOr<std::unique_ptr<Recording>> recording =
      Recording::Open({.path = dir, .camera_info_file = dir + "/camera.yaml"});
  ASSERT_TRUE(recording.ok()) << recording.status();
  EXPECT_EQ((*recording)->layout(), Recording::Layout::kTum);
  ASSERT_EQ((*recording)->size(), 3u);
  EXPECT_NEAR((*recording)->offset_s(2), 2 / 30.0, 1e-6);
  absl::StatusOr<std::shared_ptr<const RecordedFrame>> frame = (*recording)->Load(1);
  ASSERT_TRUE(frame.ok()) << frame.status();
  ASSERT_EQ((*frame)->p_SP_S.size(), static_cast<size_t>(kWidth * kHeight - 1));
  // Pixel (col 1, row 0) at 2 m.
  const Eigen::Vector3f p = (*frame)->p_SP_S.front();
  EXPECT_NEAR(p.z(), 2.0, 1e-6);
  EXPECT_NEAR(p.x(), (1 - kCx) / kFx * 2.0, 1e-5);
  EXPECT_NEAR(p.y(), (0 - kCy) / kFy * 2.0, 1e-5);
  const cv::Mat colour = camera::DecodeImage((*frame)->jpeg);
  EXPECT_NEAR(colour.at<cv::Vec3b>(10, 10)[0], 10, 6);  // frame 1's colour, not frame 0's.
  // Through the rig: camera_info_file and depth_scale keys. The rig plays in real time, so it
  // gets a one-frame recording: whenever the scan comes, it is frame 0, 1 m at TUM's scale of 5000
  // per metre, so 2 m at 2500.
  const std::string single = Dir("tum_single");
  WriteTum(single, 1);
  std::unique_ptr<Rig> rig = testing::MakeRig(
      RecordingRig(single, ", camera_info_file: " + single + "/camera.yaml, depth_scale: 2500"));
  ASSERT_NE(rig, nullptr);
  EXPECT_NEAR(ScanAt(*rig, (*rig->FindCamera("rec"))->Capture()->stamp_ns).back().z(), 2.0, 1e-6);
}

TEST(RecordingTest, BadRecordingsEndTheStartNamingFileAndKey) {
  const std::string dir = Dir("bad");
  WriteTum(dir + "/tum", 2);
  const std::string info = ", camera_info_file: " + dir + "/tum/camera.yaml";
  // A depth scale of 0.
  absl::Status zero = testing::RigError(RecordingRig(dir + "/tum", info + ", depth_scale: 0"));
  EXPECT_EQ(zero.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(zero.message()), HasSubstr("depth_scale"));
  // loop is true or false.
  absl::Status loop = testing::RigError(RecordingRig(dir + "/tum", info + ", loop: maybe"));
  EXPECT_EQ(loop.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(loop.message()), HasSubstr("loop: must be true or false"));
  // No camera_info for TUM.
  EXPECT_THAT(std::string(testing::RigError(RecordingRig(dir + "/tum")).message()),
              HasSubstr("needs camera_info_file"));
  // A missing depth image.
  fs::remove(dir + "/tum/depth/1.png");
  absl::Status missing = testing::RigError(RecordingRig(dir + "/tum", info));
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.message()), HasSubstr("depth/1.png"));
  EXPECT_THAT(std::string(missing.message()), HasSubstr("range_sensor.recording: "));
  // A depth image of the wrong size.
  WriteTum(dir + "/small", 2, kWidth - 4);
  absl::Status small = testing::RigError(
      RecordingRig(dir + "/small", ", camera_info_file: " + dir + "/small/camera.yaml"));
  EXPECT_EQ(small.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(small.message()), HasSubstr("depth/0.png' is 60x48, the camera 64x48"));
  // A PCD whose organised size disagrees with its camera.
  WriteColourPcd(dir + "/scene.pcd", Wall(1.0));
  std::ofstream(dir + "/wide.yaml") << camera::FormatCameraInfoYaml(Calibration(kWidth * 2));
  absl::Status size = testing::RigError(
      RecordingRig(dir + "/scene.pcd", ", camera_info_file: " + dir + "/wide.yaml"));
  EXPECT_EQ(size.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(size.message()), HasSubstr("is organised 64x48 but camera_info_file"));
  // A frame that is not a link, a static transform onto an existing link.
  EXPECT_THAT(
      std::string(testing::RigError("range_sensor: {id: r, driver: recording, frame_id: nowhere, "
                                    "recording: " +
                                    dir + "/scene.pcd}")
                      .message()),
      HasSubstr("range_sensor.frame_id: 'nowhere' is not a link"));
  EXPECT_THAT(
      std::string(testing::RigError("robot: {arm_tip_link: arm_end_effector, static_transforms: "
                                    "[{parent: base_link, child: mast_link}]}")
                      .message()),
      HasSubstr("static_transforms[0].child: 'mast_link' is already a link"));
  // An unorganised cloud cannot be a camera.
  std::ofstream(dir + "/flat.pcd")
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 1\n0.1 0 1\n";
  EXPECT_THAT(
      std::string(testing::RigError("cameras: [{id: c, driver: recording, frame_id: base_link, "
                                    "recording: " +
                                    dir + "/flat.pcd}]")
                      .message()),
      HasSubstr("cannot be a camera"));
}

TEST(StaticTransformsTest, AddFramesAndPlaceTheRobotInAWorldFrame) {
  std::unique_ptr<Rig> rig = testing::MakeRig(
      "base: null\nrobot: {arm_tip_link: arm_end_effector, static_transforms: ["
      "{parent: world, child: base_link, xyz: [0.5, -0.25, 0]},"
      "{parent: world, child: tripod, xyz: [0, 0, 1.2], rpy: [0, 0.5, 0]},"
      "{parent: tripod, child: tripod_optical, rpy: [-1.5707963, 0, -1.5707963]}]}");
  ASSERT_NE(rig, nullptr);
  const robot_model::RobotModel& model = rig->model();
  EXPECT_EQ(model.link(model.root_link()).name, "world");
  const Eigen::VectorXd q = rig->joints().Get().positions;
  EXPECT_TRUE(model.CalcLinkPose(*model.FindLink("base_link"), q)
                  .translation()
                  .isApprox(Eigen::Vector3d(0.5, -0.25, 0)));
  // The optical frame looks along the tripod's x, pitched 0.5 rad down.
  const Eigen::Vector3d z_W =
      model.CalcLinkPose(*model.FindLink("tripod_optical"), q).linear().col(2);
  EXPECT_TRUE(z_W.isApprox(Eigen::Vector3d(std::cos(0.5), 0, -std::sin(0.5)), 1e-6))
      << z_W.transpose();
  // A frame that does not exist as a parent, an arm chain through the pan-tilt unit.
  EXPECT_THAT(std::string(testing::RigError("robot: {arm_tip_link: arm_end_effector, "
                                            "static_transforms: [{parent: nowhere, child: c}]}")
                              .message()),
              HasSubstr("static_transforms[0].parent: 'nowhere' is not a link"));
  // Lengths and angles beyond +-1e4 (docs/limits.md), a root's new parent included.
  for (const char* transform : {"{parent: base_link, child: c, xyz: [1e308, 0, 0]}",
                                "{parent: world, child: base_link, xyz: [0, 0, 2e4]}",
                                "{parent: base_link, child: c, rpy: [0, 1e300, 0]}"}) {
    EXPECT_THAT(std::string(testing::RigError(std::string("robot: {arm_tip_link: arm_end_effector, "
                                                          "static_transforms: [") +
                                              transform + "]}")
                                .message()),
                HasSubstr("is beyond +-1e4"))
        << transform;
  }
  EXPECT_THAT(std::string(testing::RigError("robot: {arm_tip_link: arm_end_effector, "
                                            "static_transforms: [{parent: base_link, "
                                            "child: 'cam\"/><link name=\"x'}]}")
                              .message()),
              HasSubstr("static_transforms[0].child: 'cam\"/><link name=\"x' may hold only"));
  EXPECT_THAT(std::string(testing::RigError("robot: {arm_base_link: base_link, arm_tip_link: "
                                            "lidar_link}")
                              .message()),
              HasSubstr("robot.arm_tip_link: the arm chain from 'base_link' to 'lidar_link' runs "
                        "through the pan-tilt joint 'ptu_pan'"));
}

}  // namespace
}  // namespace designate::hardware
