#pragma once

// The arm geometries with a closed-form (or one-dimensional search) inverse kinematics, and
// their solvers, on the product-of-exponentials form of a six-joint revolute arm. Internal to
// ClosedFormIk; declared here to be tested on their own.
//
// Each solver takes G = X_BTool_target * X_BTool_home^-1 and returns every dq with
//   exp(xi_1 dq_1) ... exp(xi_6 dq_6) = G
// that its geometry yields (unpolished, limits unchecked, possibly with duplicates).

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "libs/kinematics/screw_chain.h"

namespace designate::kinematics::closed_form {

using Joints6 = std::array<double, 6>;

/// How three joints a, b, c place a point: e_a e_b e_c x = y.
enum class Positioning {
  kParallelBC,   // b and c parallel: the height along b fixes a (subproblem 4), then 3 and 1.
  kIntersectBC,  // b and c meet: the distance to their meeting point fixes a (subproblem 3).
  kParallelAB,   // the same on the reversed triple.
  kIntersectAB,
};

enum class Family {
  kSphericalWrist,   // joints 4-6 meet at a point: position by 1-3, then orientation by 4-6.
  kThreeParallel,    // joints 2-4 parallel and 5, 6 meeting (the UR family).
  kWristPairSearch,  // joints 4, 5 meet: a 1D search over joint 6, positioning by 1-3.
};

struct Structure {
  Family family = Family::kSphericalWrist;
  Positioning positioning = Positioning::kParallelBC;  // of joints 1-3 (not kThreeParallel).
  bool reversed = false;                               // found on the chain taken tool to base.
  int search_samples = 256;  // kWristPairSearch: samples of joint 6 over a turn.

  bool searches() const { return family == Family::kWristPairSearch; }
  /// "spherical wrist (joints 4, 5, 6 meet), positioning by joints 1, 2, 3 with 2, 3 parallel",
  /// where numbers[i] is the arm's number for joint i + 1 of the six (a held joint is skipped).
  std::string Describe(const std::array<int, 6>& numbers = {1, 2, 3, 4, 5, 6}) const;
};

/// The first family (in the order above, each tried forward and reversed) that fits the six
/// screws, with axes parallel or meeting within `tolerance` (rad, m).
std::optional<Structure> Classify(const std::vector<JointScrew>& screws, double tolerance);

/// Every solution the structure yields, appended to *out (joint order of `chain`, unreversed).
void Solve(const Structure& structure, const ScrewChain& chain, const Eigen::Isometry3d& G,
           std::vector<Joints6>* out);

}  // namespace designate::kinematics::closed_form
