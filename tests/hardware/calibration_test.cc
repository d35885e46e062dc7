#include "libs/camera/calibration.h"

#include <gtest/gtest.h>

#include <random>

#include "hardware_gateway/sim/renderer.h"
#include "hardware_gateway/sim/scene.h"

namespace designate::hardware {
namespace {

// The simulated camera renders the built-in calibration board at known poses; calibrating from
// those images must recover the camera's intrinsics.
TEST(CalibrationTest, RecoversTheSimulatedCamerasIntrinsics) {
  camera::CameraCalibration truth;
  truth.width = 1280;
  truth.height = 720;
  truth.K = {920, 0, 640, 0, 915, 362, 0, 0, 1};
  truth.D = {-0.08, 0.03, 0, 0, 0};
  absl::StatusOr<SceneRenderer> renderer = SceneRenderer::Create(truth, 2);
  ASSERT_TRUE(renderer.ok()) << renderer.status();
  absl::StatusOr<Scene> scene = LoadScene("calibration_board");
  ASSERT_TRUE(scene.ok()) << scene.status();
  Shape board = *scene->Find("board");
  Ground none;
  none.present = false;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<std::string, std::string>> images;
  for (int i = 0; i < 20; ++i) {
    // Camera optical frame = world. The board faces the camera (+z_board towards -z), tilted.
    board.X_WS = Eigen::Translation3d(0.25 * u(rng), 0.15 * u(rng), 1.3 + 0.2 * u(rng)) *
                 Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(M_PI + 0.5 * u(rng), Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(0.2 * u(rng), Eigen::Vector3d::UnitZ());
    const std::vector<uint8_t> bgr = renderer->Render(
        ShapeSet(none, {board}), Eigen::Isometry3d::Identity(), Lighting{.ambient = 1.0});
    images.emplace_back("board_" + std::to_string(i), renderer->EncodeJpeg(bgr, 95));
  }
  absl::StatusOr<camera::CalibrationResult> result =
      camera::CalibrateCamera(images, {9, 6, 0.04}, "sim");
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_GE(result->images_used, 15);
  const auto& K = result->camera.calibration.K;
  EXPECT_NEAR(K[0], 920, 0.005 * 920);
  EXPECT_NEAR(K[4], 915, 0.005 * 915);
  EXPECT_NEAR(K[2], 640, 0.005 * 640);
  EXPECT_NEAR(K[5], 362, 0.005 * 362);
  EXPECT_LT(result->rms_reprojection_px, 0.5);
  std::printf("recovered fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f, rms %.3f px from %d images\n",
              K[0], K[4], K[2], K[5], result->camera.calibration.D[0], result->rms_reprojection_px,
              result->images_used);
}

TEST(CalibrationTest, TooFewBoardsOrBadImagesAreRefused) {
  EXPECT_EQ(camera::CalibrateCamera({{"a", "not an image"}}, {9, 6, 0.04}, "c").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(camera::CalibrateCamera({}, {1, 6, 0.04}, "c").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(camera::CalibrateCamera({}, {9, 6, 0.04}, "c").status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace designate::hardware
