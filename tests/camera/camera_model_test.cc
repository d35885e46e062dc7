// Pixel to ray and back, for every distortion model, over the whole image.
#include "libs/camera/camera_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace designate::camera {
namespace {

struct ModelCase {
  const char* name;
  std::string model;
  std::vector<double> D;
  double focal;  // px
};

void PrintTo(const ModelCase& c, std::ostream* os) { *os << c.name; }

CameraCalibration Calibration(const ModelCase& c) {
  CameraCalibration calibration;
  calibration.width = 1280;
  calibration.height = 720;
  calibration.distortion_model = c.model;
  calibration.D = c.D;
  calibration.K = {c.focal, 0, 641.3, 0, c.focal * 1.01, 358.7, 0, 0, 1};
  return calibration;
}

const ModelCase kModels[] = {
    {"NoDistortion", "plumb_bob", {0, 0, 0, 0, 0}, 900},
    {"PlumbBobMild", "plumb_bob", {-0.05, 0.01, 0.0005, -0.0003, 0.0}, 900},
    {"PlumbBobStrong", "plumb_bob", {-0.3, 0.1, 0.002, -0.001, -0.01}, 900},
    {"RationalPolynomialStrong",
     "rational_polynomial",
     {-0.25, 0.08, 0.001, -0.0005, 0.0, 0.1, 0.0, 0.02},
     900},
    {"EquidistantWide", "equidistant", {0.05, -0.01, 0.002, -0.0005}, 600},
};

class CameraModelTest : public ::testing::TestWithParam<ModelCase> {};

TEST_P(CameraModelTest, ProjectOfPixelToRayIsThePixelOverTheWholeImage) {
  absl::StatusOr<CameraModel> camera = CameraModel::Create(Calibration(GetParam()));
  ASSERT_TRUE(camera.ok()) << camera.status();
  double worst = 0;
  for (double v = -0.5; v < 720 - 0.5; v += 23.9) {
    for (double u = -0.5; u < 1280 - 0.5; u += 31.7) {
      const Eigen::Vector2d px(u, v);
      absl::StatusOr<Eigen::Vector3d> ray = camera->PixelToRay(px);
      ASSERT_TRUE(ray.ok()) << ray.status();
      EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
      absl::StatusOr<Eigen::Vector2d> back = camera->Project(*ray);
      ASSERT_TRUE(back.ok()) << back.status();
      worst = std::max(worst, (*back - px).norm());
    }
  }
  EXPECT_LT(worst, 1e-6) << "worst round trip error, px";
}

INSTANTIATE_TEST_SUITE_P(Models, CameraModelTest, ::testing::ValuesIn(kModels),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(CameraModelTest, CentreRayOfAnUndistortedCameraIsTheOpticalAxis) {
  CameraCalibration calibration = Calibration(kModels[0]);
  calibration.K = {900, 0, 640, 0, 900, 360, 0, 0, 1};
  const CameraModel camera = *CameraModel::Create(calibration);
  EXPECT_TRUE(camera.PixelToRay({640, 360})->isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // 900 px right of centre at f = 900 px: 45 degrees to the right (+x).
  const Eigen::Vector3d right = *camera.PixelToRay({1279, 360});
  EXPECT_NEAR(std::atan2(right.x(), right.z()), std::atan(639.0 / 900.0), 1e-12);
}

TEST(CameraModelTest, RectifiedImagesUsePAndR) {
  CameraCalibration calibration = Calibration(kModels[2]);
  const double c = std::cos(0.05), s = std::sin(0.05);
  calibration.R = {c, 0, s, 0, 1, 0, -s, 0, c};
  calibration.P = {850, 0, 630, 0, 0, 850, 350, 0, 0, 0, 1, 0};
  const CameraModel camera = *CameraModel::Create(calibration);
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(10, 20), Eigen::Vector2d(640, 360), Eigen::Vector2d(1200, 700)}) {
    const Eigen::Vector3d ray = *camera.PixelToRay(px, ImageKind::kRectified);
    EXPECT_LT((*camera.Project(ray, ImageKind::kRectified) - px).norm(), 1e-9);
  }
}

TEST(CameraModelTest, BadCalibrationsAndPixelsAreInvalidArguments) {
  CameraCalibration calibration = Calibration(kModels[1]);
  calibration.distortion_model = "kannala";
  EXPECT_THAT(std::string(CameraModel::Create(calibration).status().message()),
              ::testing::HasSubstr("kannala"));
  calibration = Calibration(kModels[1]);
  calibration.D = {0.1, 0.2};
  EXPECT_THAT(std::string(CameraModel::Create(calibration).status().message()),
              ::testing::HasSubstr("needs 5"));
  calibration = Calibration(kModels[1]);
  calibration.K[0] = 0;
  EXPECT_EQ(CameraModel::Create(calibration).status().code(), absl::StatusCode::kInvalidArgument);
  calibration = Calibration(kModels[1]);
  calibration.K[2] = NAN;
  EXPECT_EQ(CameraModel::Create(calibration).status().code(), absl::StatusCode::kInvalidArgument);
  calibration = Calibration(kModels[1]);
  calibration.R = {1, 0, 0, 0, 1, 0, 0, 0, 2};
  EXPECT_THAT(std::string(CameraModel::Create(calibration).status().message()),
              ::testing::HasSubstr("rotation"));
  const CameraModel camera = *CameraModel::Create(Calibration(kModels[1]));
  EXPECT_THAT(std::string(camera.PixelToRay({1280, 10}).status().message()),
              ::testing::HasSubstr("outside"));
  EXPECT_EQ(camera.PixelToRay({NAN, 10}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(camera.Project({0, 0, -1}).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace designate::camera
