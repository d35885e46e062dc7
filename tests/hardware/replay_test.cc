#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "hardware_gateway/replay/pcd_header.h"
#include "hardware_gateway/sim/renderer.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/camera/image_codec.h"
#include "tests/hardware/rig_fixture.h"
#include "tests/support/shared_data.h"

namespace designate::hardware {
namespace {

using ::testing::HasSubstr;

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/replay_test_" + name; }

std::vector<Eigen::Vector3f> SweepAll(Rig& rig, std::vector<ScanLine>* lines = nullptr) {
  std::vector<Eigen::Vector3f> points;
  absl::StatusOr<double> done = rig.range_sensor()->Sweep({}, [&](ScanLine line) {
    points.insert(points.end(), line.p_SP_S.begin(), line.p_SP_S.end());
    if (lines) lines->push_back(std::move(line));
    return true;
  });
  EXPECT_TRUE(done.ok()) << done.status();
  return points;
}

std::string ReplaySensor(const std::string& pcd, const std::string& extra = "") {
  return "range_sensor: {id: kinect, driver: replay, frame_id: kinect_optical, pcd_file: " + pcd +
         ", pose_frame: base_link, xyz: [0.1, 0.2, 1.0], rpy: [0, 0.5, 0]" + extra + "}";
}

TEST(ReplayTest, MilkPcdReturnsEveryPoint) {
  DESIGNATE_SKIP_WITHOUT_SHARED("clouds/milk.pcd");
  const std::string milk = designate::testing::SharedDir() + "/clouds/milk.pcd";
  std::unique_ptr<Rig> rig = testing::MakeRig(ReplaySensor(milk, ", points_per_line: 5000"));
  ASSERT_NE(rig, nullptr);
  std::vector<ScanLine> lines;
  EXPECT_EQ(SweepAll(*rig, &lines).size(), 13704u);
  ASSERT_EQ(lines.size(), 3u);
  Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
  expected.translation() = Eigen::Vector3d(0.1, 0.2, 1.0);
  expected.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(lines[0].X_WS.isApprox(expected, 1e-12));
}

TEST(ReplayTest, AsciiAndBinaryPcdOrganisedOrNot) {
  const std::string ascii = Temp("ascii.pcd");
  std::ofstream(ascii)
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n1 2 3\n4 5 6\nnan nan nan\n7 8 9\n";
  std::unique_ptr<Rig> rig = testing::MakeRig(ReplaySensor(ascii));
  ASSERT_NE(rig, nullptr);
  const std::vector<Eigen::Vector3f> points = SweepAll(*rig);
  ASSERT_EQ(points.size(), 3u);  // the NaN point of the organised cloud is dropped.
  EXPECT_EQ(points[2], Eigen::Vector3f(7, 8, 9));

  const std::string binary = Temp("binary.pcd");
  {
    std::ofstream out(binary, std::ios::binary);
    out << "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH "
           "3\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary\n";
    for (float v = 0; v < 12; ++v) out.write(reinterpret_cast<const char*>(&v), 4);
  }
  rig = testing::MakeRig(ReplaySensor(binary));
  ASSERT_NE(rig, nullptr);
  const std::vector<Eigen::Vector3f> binary_points = SweepAll(*rig);
  ASSERT_EQ(binary_points.size(), 3u);
  EXPECT_EQ(binary_points[1], Eigen::Vector3f(4, 5, 6));
}

TEST(ReplayTest, MissingOrMalformedRecordingsAreNamed) {
  absl::Status missing = testing::RigError(ReplaySensor("/nonexistent/cloud.pcd"));
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.message()), HasSubstr("/nonexistent/cloud.pcd"));
  const std::string junk = Temp("junk.pcd");
  std::ofstream(junk) << "this is not a point cloud\n";
  absl::Status malformed = testing::RigError(ReplaySensor(junk));
  EXPECT_EQ(malformed.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(malformed.message()), HasSubstr(junk));
}

camera::NamedCalibration SmallCamera() {
  camera::NamedCalibration camera;
  camera.camera_name = "front";
  camera.calibration.width = 320;
  camera.calibration.height = 240;
  camera.calibration.K = {300.5, 0, 160.25, 0, 301.75, 119.5, 0, 0, 1};
  camera.calibration.D = {-0.1, 0.01, 0.001, -0.002, 0.0};
  return camera;
}

// Found by the PCD header fuzzer: a COUNT or WIDTH so large that the byte count overflowed
// (undefined behaviour) instead of being refused.
TEST(ReplayTest, HugeCountsInAPcdHeaderAreRefusedNotOverflowed) {
  const std::string path = ::testing::TempDir() + "/huge_count.pcd";
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4306466688538014150\n"
      "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n";
  std::ofstream(path) << header;
  absl::Status status = CheckPcdFile(path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr("COUNT 4306466688538014150"));
  std::ofstream(path) << "VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nCOUNT 1\nWIDTH 4294967296000\n"
                         "HEIGHT 4294967296000\nPOINTS 0\nDATA binary\n";
  status = CheckPcdFile(path);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr("out of range"));
}

TEST(ReplayTest, CameraInfoYamlRoundTrips) {
  const camera::NamedCalibration camera = SmallCamera();
  absl::StatusOr<camera::NamedCalibration> parsed =
      camera::ParseCameraInfoYaml(camera::FormatCameraInfoYaml(camera), "round trip");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->camera_name, "front");
  EXPECT_EQ(parsed->calibration.K, camera.calibration.K);
  EXPECT_EQ(parsed->calibration.D, camera.calibration.D);
  EXPECT_EQ(parsed->calibration.P[0], 300.5);
  const absl::Status bad =
      camera::ParseCameraInfoYaml(
          "image_width: 10\nimage_height: 10\ncamera_matrix: {rows: 3, cols: 3, data: [1, 2]}\n",
          "bad.yaml")
          .status();
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.message()),
              HasSubstr("bad.yaml: 'camera_matrix' says 3x3 but holds 2 values"));
}

TEST(ReplayTest, ARecordedImageAndItsCameraInfoReplay) {
  const camera::NamedCalibration camera = SmallCamera();
  const std::string info = Temp("front.yaml");
  std::ofstream(info) << camera::FormatCameraInfoYaml(camera);
  absl::StatusOr<SceneRenderer> renderer = SceneRenderer::Create(camera.calibration);
  ASSERT_TRUE(renderer.ok());
  const std::string jpeg = renderer->EncodeJpeg(
      renderer->Render(ShapeSet(Ground{}, {}), Eigen::Isometry3d::Identity(), Lighting{}), 90);
  const std::string png = Temp("front.png");
  std::ofstream(png, std::ios::binary) << *camera::EncodeForFile(jpeg, png);
  // Relative paths resolve against the config file's directory.
  std::unique_ptr<Rig> rig = testing::MakeRig(
      "cameras: [{id: front, driver: replay, frame_id: chassis_camera_optical_frame,"
      " image_file: replay_test_front.png, camera_info_file: replay_test_front.yaml}]",
      ::testing::TempDir());
  ASSERT_NE(rig, nullptr);
  absl::StatusOr<CameraImage> frame = (*rig->FindCamera("front"))->Capture();
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(frame->width, 320);
  EXPECT_EQ(static_cast<uint8_t>(frame->jpeg[0]), 0xFF);  // PNG re-encoded as JPEG.
  EXPECT_EQ((*rig->FindCamera("front"))->calibration().K, camera.calibration.K);

  camera::NamedCalibration wrong = camera;
  wrong.calibration.width = 640;
  std::ofstream(Temp("wrong.yaml")) << camera::FormatCameraInfoYaml(wrong);
  const absl::Status mismatch = testing::RigError(
      "cameras: [{id: front, driver: replay, frame_id: base_link, image_file: " + png +
      ", camera_info_file: " + Temp("wrong.yaml") + "}]");
  EXPECT_EQ(mismatch.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(mismatch.message()),
              HasSubstr("is 320x240 but its camera_info says 640x240"));
}

}  // namespace
}  // namespace designate::hardware
