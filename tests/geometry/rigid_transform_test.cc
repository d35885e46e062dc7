// Properties of the rigid-transform helpers over many random transforms (fixed seed): Compose
// agrees with Eigen's product, X * X^-1 = I, MakeTransform's rpy convention, RotationDistance is
// a metric on rotations, and the finiteness checks.

#include "libs/geometry/rigid_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace designate::geometry {
namespace {

class RandomTransforms : public ::testing::Test {
 protected:
  Eigen::Isometry3d Random() {
    std::uniform_real_distribution<double> u(-3, 3);
    return MakeTransform(Eigen::Vector3d(u(rng_), u(rng_), u(rng_)),
                         Eigen::Vector3d(u(rng_), u(rng_) / 2, u(rng_)));
  }
  std::mt19937 rng_{20261222};
};

TEST_F(RandomTransforms, ComposeIsEigensProductAndInverseCancels) {
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Isometry3d X_AB = Random(), X_BC = Random();
    EXPECT_TRUE(Compose(X_AB, X_BC).isApprox(X_AB * X_BC, 1e-12));
    EXPECT_TRUE(Compose(X_AB, X_AB.inverse()).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
    const Eigen::Vector3d p_CoQ_C = X_BC.translation();
    EXPECT_TRUE((Compose(X_AB, X_BC) * p_CoQ_C).isApprox(X_AB * (X_BC * p_CoQ_C), 1e-12));
  }
}

TEST(MakeTransformTest, RollPitchYawAreFixedAxesZYX) {
  const Eigen::Vector3d rpy(0.3, -0.7, 1.9);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  const Eigen::Isometry3d X = MakeTransform(Eigen::Vector3d(1, 2, 3), rpy);
  EXPECT_TRUE(X.linear().isApprox(expected, 1e-12));
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // A quaternion that is not unit length is normalised.
  const Eigen::Isometry3d Q = MakeTransform(
      Eigen::Vector3d::Zero(), Eigen::Quaterniond(2 * Eigen::Quaterniond(expected).coeffs()));
  EXPECT_TRUE(Q.linear().isApprox(expected, 1e-12));
}

TEST_F(RandomTransforms, RotationDistanceIsAMetric) {
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d a = Random().linear(), b = Random().linear(), c = Random().linear();
    EXPECT_NEAR(RotationDistance(a, a), 0.0, 1e-6);
    EXPECT_NEAR(RotationDistance(a, b), RotationDistance(b, a), 1e-9);
    EXPECT_LE(RotationDistance(a, c), RotationDistance(a, b) + RotationDistance(b, c) + 1e-9);
    EXPECT_GE(RotationDistance(a, b), 0.0);
    EXPECT_LE(RotationDistance(a, b), M_PI + 1e-9);
  }
  const Eigen::Matrix3d turned =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(RotationDistance(Eigen::Matrix3d::Identity(), turned), 0.5, 1e-12);
}

TEST(FiniteTest, NaNAndInfinityAreRefusedNamingTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(CheckFinite(Eigen::Vector3d(1, 2, 3), "p").ok());
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, inf, 0)}) {
    const absl::Status s = CheckFinite(bad, "the origin");
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("the origin"), std::string::npos) << s;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(IsFinite(X));
  X.linear()(1, 2) = nan;
  EXPECT_FALSE(IsFinite(X));
}

}  // namespace
}  // namespace designate::geometry
