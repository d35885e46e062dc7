// designate-cli record's maths: a 3D sensor's points organised in a camera's image, written as a
// PCD the recording driver reads back as the same camera and the same points.
#include "hardware_gateway/replay/organised_pcd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "hardware_gateway/replay/recording.h"

namespace designate::hardware {
namespace {

camera::CameraModel Pinhole(int width, int height) {
  camera::CameraCalibration c;
  c.width = width;
  c.height = height;
  c.K = {0.9 * width, 0, width / 2.0 - 0.5, 0, 0.9 * width, height / 2.0 - 0.5, 0, 0, 1};
  c.D = {0, 0, 0, 0, 0};
  return *camera::CameraModel::Create(c);
}

TEST(OrganisedPcdTest, EachPixelKeepsTheNearestPointThatLandsInIt) {
  const camera::CameraModel camera = Pinhole(40, 30);
  const cv::Mat image(30, 40, CV_8UC3, cv::Scalar(1, 2, 3));
  const Eigen::Vector3f near(0, 0, 1), far(0, 0, 3), behind(0, 0, -1), outside(5, 0, 1);
  absl::StatusOr<OrganisedCloud> cloud =
      OrganiseInCamera(camera, {far, near, behind, outside}, image);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->points_kept, 1);
  // (0, 0, 1) projects to the principal point (19.5, 14.5): pixel (20, 15) after rounding.
  EXPECT_EQ(cloud->p_CP_C[15 * 40 + 20], near);
  EXPECT_TRUE(std::isnan(cloud->p_CP_C[0].x()));
  EXPECT_EQ(OrganiseInCamera(camera, {}, cv::Mat(10, 10, CV_8UC3)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(OrganisedPcdTest, AWrittenRecordingReplaysAsTheSameCameraAndPoints) {
  const int width = 64, height = 48;
  const camera::CameraModel camera = Pinhole(width, height);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> depth(0.5, 4.0);
  std::vector<Eigen::Vector3f> points;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      if ((row + col) % 7 == 0) continue;  // holes.
      const Eigen::Vector3d ray = *camera.PixelToRay(Eigen::Vector2d(col, row));
      points.push_back((ray / ray.z() * depth(rng)).cast<float>());
    }
  }
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, 0, 255);
  absl::StatusOr<OrganisedCloud> cloud = OrganiseInCamera(camera, points, image);
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->points_kept, static_cast<int>(points.size()));
  const std::string path = ::testing::TempDir() + "/record_test.pcd";
  ASSERT_TRUE(WriteColourPcd(path, *cloud).ok());
  absl::StatusOr<std::unique_ptr<hardware::Recording>> recording =
      hardware::Recording::Open({.path = path});
  ASSERT_TRUE(recording.ok()) << recording.status();
  ASSERT_TRUE((*recording)->has_colour());
  const camera::CameraCalibration& fitted = *(*recording)->calibration();
  EXPECT_NEAR(fitted.K[0], camera.calibration().K[0], 1e-3);
  EXPECT_NEAR(fitted.K[2], camera.calibration().K[2], 1e-3);
  EXPECT_NEAR(fitted.K[5], camera.calibration().K[5], 1e-3);
  absl::StatusOr<std::shared_ptr<const hardware::RecordedFrame>> frame = (*recording)->Load(0);
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ((*frame)->p_SP_S.size(), points.size());
  EXPECT_EQ((*frame)->p_SP_S.front(), points.front());
}

}  // namespace
}  // namespace designate::hardware
