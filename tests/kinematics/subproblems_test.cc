#include "libs/kinematics/subproblems.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace designate::kinematics::subproblem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kCases = 2000;

Eigen::Vector3d RandomVector(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
}

double RandomAngle(std::mt19937& rng) {
  return std::uniform_real_distribution<double>(-kPi, kPi)(rng);
}

double AngleError(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

// Each property: build the problem from known angles, then the solver must return those angles
// among its solutions, and every solution it returns must solve the problem.

TEST(SubproblemsTest, RotationAngleRecoversTheAngle) {
  std::mt19937 rng(1);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d k = RandomVector(rng).normalized(), p = RandomVector(rng);
    const double theta = RandomAngle(rng);
    EXPECT_LT(AngleError(RotationAngle(k, p, Rotate(k, theta, p)), theta), 1e-9);
  }
}

TEST(SubproblemsTest, TwoRotationsFindsTheGeneratingPairAndOnlySolutions) {
  std::mt19937 rng(2);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d k1 = RandomVector(rng).normalized(), k2 = RandomVector(rng).normalized();
    const Eigen::Vector3d p = RandomVector(rng);
    const double t1 = RandomAngle(rng), t2 = RandomAngle(rng);
    const Eigen::Vector3d q = Rotate(k1, t1, Rotate(k2, t2, p));
    const AnglePairs solutions = TwoRotations(k1, k2, p, q);
    ASSERT_EQ(solutions.count, 2);
    bool found = false;
    for (int s = 0; s < solutions.count; ++s) {
      const auto& [a, b] = solutions.value[s];
      EXPECT_LT((Rotate(k1, a, Rotate(k2, b, p)) - q).norm(), 1e-8 * (1 + p.norm()));
      found |= AngleError(a, t1) < 1e-7 && AngleError(b, t2) < 1e-7;
    }
    EXPECT_TRUE(found) << "case " << i;
  }
}

TEST(SubproblemsTest, RotationToDistanceFindsTheAngleAndOnlySolutions) {
  std::mt19937 rng(3);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d k = RandomVector(rng).normalized(), p = RandomVector(rng),
                          q = RandomVector(rng);
    const double theta = RandomAngle(rng);
    const double d = (Rotate(k, theta, p) - q).norm();
    const Angles solutions = RotationToDistance(k, p, q, d);
    ASSERT_EQ(solutions.count, 2);
    bool found = false;
    for (int s = 0; s < solutions.count; ++s) {
      EXPECT_NEAR((Rotate(k, solutions.value[s], p) - q).norm(), d, 1e-8);
      found |= AngleError(solutions.value[s], theta) < 1e-6;
    }
    EXPECT_TRUE(found) << "case " << i;
  }
}

TEST(SubproblemsTest, RotationToHeightFindsTheAngleAndOnlySolutions) {
  std::mt19937 rng(4);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d k = RandomVector(rng).normalized(), h = RandomVector(rng).normalized(),
                          p = RandomVector(rng);
    const double theta = RandomAngle(rng);
    const double d = h.dot(Rotate(k, theta, p));
    const Angles solutions = RotationToHeight(k, h, p, d);
    ASSERT_EQ(solutions.count, 2);
    bool found = false;
    for (int s = 0; s < solutions.count; ++s) {
      EXPECT_NEAR(h.dot(Rotate(k, solutions.value[s], p)), d, 1e-8);
      found |= AngleError(solutions.value[s], theta) < 1e-6;
    }
    EXPECT_TRUE(found) << "case " << i;
  }
}

TEST(SubproblemsTest, UnreachableTargetsHaveNoSolution) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  // A point 1 m from the axis never comes within 0.5 m of a point 3 m away in its plane.
  EXPECT_EQ(RotationToDistance(z, x, 3 * x, 0.5).count, 0);
  // A unit vector's height never reaches 2.
  EXPECT_EQ(RotationToHeight(z, x, x, 2.0).count, 0);
  // About x, (0.8, 0, 0.6) keeps x = 0.8; about z it then never reaches the z axis.
  EXPECT_EQ(TwoRotations(z, x, Eigen::Vector3d(0.8, 0, 0.6), z).count, 0);
}

TEST(SubproblemsTest, ATangentCaseGivesItsDoubleRootTwice) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  // (1, 0, 0) about z is at distance 2 from (3, 0, 0) only at theta = 0.
  const Angles solutions = RotationToDistance(z, x, 3 * x, 2.0 + 1e-12);
  ASSERT_EQ(solutions.count, 2);
  EXPECT_NEAR(solutions.value[0], 0.0, 1e-5);
  EXPECT_NEAR(solutions.value[1], 0.0, 1e-5);
}

}  // namespace
}  // namespace designate::kinematics::subproblem
