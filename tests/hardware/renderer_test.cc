#include "hardware_gateway/sim/renderer.h"

#include <gtest/gtest.h>

namespace designate::hardware {
namespace {

camera::CameraCalibration Camera(std::vector<double> D) {
  camera::CameraCalibration c;
  c.width = 640;
  c.height = 480;
  c.K = {600, 0, 318.5, 0, 610, 241.25, 0, 0, 1};
  c.distortion_model = D.size() == 8 ? "rational_polynomial" : "plumb_bob";
  c.D = std::move(D);
  return c;
}

// Renders a small white ball at p_C (camera at the world origin) and returns the centroid of
// how much each pixel differs from the sky.
Eigen::Vector2d BlobCentroid(const SceneRenderer& renderer, const std::vector<uint8_t>& sky,
                             const Eigen::Vector3d& p_C) {
  Shape ball;
  ball.kind = Shape::Kind::kSphere;
  ball.radius = 0.012;
  ball.color = {255, 255, 255};
  ball.X_WS.translation() = p_C;
  Ground none;
  none.present = false;
  const std::vector<uint8_t> bgr = renderer.Render(
      ShapeSet(none, {ball}), Eigen::Isometry3d::Identity(), Lighting{.ambient = 1.0});
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0;
  for (int y = 0; y < renderer.height(); ++y) {
    for (int x = 0; x < renderer.width(); ++x) {
      const size_t i = (static_cast<size_t>(y) * renderer.width() + x) * 3 + 2;  // red channel.
      const double w = std::abs(static_cast<double>(bgr[i]) - sky[i]);
      sum += w * Eigen::Vector2d(x, y);
      weight += w;
    }
  }
  return sum / weight;
}

class RendererProjectionTest : public ::testing::TestWithParam<std::vector<double>> {};

// A scene point's rendered pixel is its projection through K and D, across the image.
TEST_P(RendererProjectionTest, RenderedPointsSitWhereTheCameraModelProjectsThem) {
  const camera::CameraCalibration calibration = Camera(GetParam());
  absl::StatusOr<SceneRenderer> renderer = SceneRenderer::Create(calibration, 3);
  ASSERT_TRUE(renderer.ok()) << renderer.status();
  absl::StatusOr<camera::CameraModel> model = camera::CameraModel::Create(calibration);
  ASSERT_TRUE(model.ok());
  Ground none;
  none.present = false;
  const std::vector<uint8_t> sky =
      renderer->Render(ShapeSet(none, {}), Eigen::Isometry3d::Identity(), Lighting{.ambient = 1.0});
  for (const Eigen::Vector2d& target :
       {Eigen::Vector2d(320, 240), Eigen::Vector2d(60, 50), Eigen::Vector2d(590, 430),
        Eigen::Vector2d(100, 400), Eigen::Vector2d(500, 80)}) {
    const Eigen::Vector3d p_C = 2.5 * *model->PixelToRay(target) / model->PixelToRay(target)->z();
    const Eigen::Vector2d expected = *model->Project(p_C);
    const Eigen::Vector2d rendered = BlobCentroid(*renderer, sky, p_C);
    EXPECT_LT((rendered - expected).norm(), 0.1)
        << "target " << target.transpose() << " rendered at " << rendered.transpose()
        << ", projects to " << expected.transpose();
  }
}

std::string DistortionName(const ::testing::TestParamInfo<std::vector<double>>& param) {
  const char* names[] = {"Pinhole", "PlumbBob", "RationalPolynomial"};
  return names[param.index];
}

INSTANTIATE_TEST_SUITE_P(Distortion, RendererProjectionTest,
                         ::testing::Values(std::vector<double>{0, 0, 0, 0, 0},
                                           std::vector<double>{-0.25, 0.08, 0.001, -0.0015, 0.0},
                                           std::vector<double>{-0.1, 0.02, 0, 0, 0, 0.01, 0.0,
                                                               0.0}),
                         DistortionName);

TEST(RendererTest, RefusesModelsItCannotRenderAndBadSupersampling) {
  camera::CameraCalibration fisheye = Camera({0.1, 0.01, 0, 0});
  fisheye.distortion_model = "equidistant";
  EXPECT_EQ(SceneRenderer::Create(fisheye).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SceneRenderer::Create(Camera({0, 0, 0, 0, 0}), 9).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(RendererTest, EncodesAJpegOfTheImageSize) {
  absl::StatusOr<SceneRenderer> renderer = SceneRenderer::Create(Camera({0, 0, 0, 0, 0}));
  ASSERT_TRUE(renderer.ok());
  const std::vector<uint8_t> image =
      renderer->Render(ShapeSet(Ground{}, {}), Eigen::Isometry3d::Identity(), Lighting{});
  const std::string jpeg = renderer->EncodeJpeg(image, 90);
  ASSERT_GT(jpeg.size(), 100u);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[1]), 0xD8);
}

}  // namespace
}  // namespace designate::hardware
