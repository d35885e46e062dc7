#include "libs/kinematics/closed_form_families.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "libs/kinematics/subproblems.h"

namespace designate::kinematics::closed_form {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Joints3 = std::array<double, 3>;
constexpr double kPi = std::numbers::pi;

Matrix3d Rotation(const JointScrew& s, double q) {
  return Eigen::AngleAxisd(q, s.h).toRotationMatrix();
}

/// A unit vector perpendicular to h.
Vector3d Perpendicular(const Vector3d& h) {
  return (std::abs(h.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY()).cross(h).normalized();
}

double DistanceFromAxis(const JointScrew& s, const Vector3d& x) {
  const Vector3d r = x - s.p;
  return (r - s.h.dot(r) * s.h).norm();
}

/// Up to four placements in fixed slots (outer branch * 2 + inner branch), so that a 1D search
/// can follow one slot as its parameter moves.
struct Placements {
  std::array<Joints3, 4> q{};
  std::array<bool, 4> valid{};
};

/// e_a e_b e_c x = y with b parallel to c: h_b . (e_a^-1 y) = h_b . x fixes a; then the distance
/// of e_c x from axis b fixes c; b turns e_c x onto the target.
Placements PlaceParallelBC(const JointScrew& a, const JointScrew& b, const JointScrew& c,
                           const Vector3d& x, const Vector3d& y) {
  Placements out;
  const subproblem::Angles qa =
      subproblem::RotationToHeight(-a.h, b.h, y - a.p, b.h.dot(x) - b.h.dot(a.p));
  const Vector3d c0 = b.p + b.h.dot(x - b.p) * b.h;  // on axis b, at the height of x.
  for (int i = 0; i < qa.count; ++i) {
    const Vector3d y_a = a.MovePoint(-qa.value[i], y);
    const subproblem::Angles qc =
        subproblem::RotationToDistance(c.h, x - c.p, c0 - c.p, DistanceFromAxis(b, y_a));
    for (int j = 0; j < qc.count; ++j) {
      const Vector3d z = c.MovePoint(qc.value[j], x);
      out.q[2 * i + j] = {qa.value[i], subproblem::RotationAngle(b.h, z - b.p, y_a - b.p),
                          qc.value[j]};
      out.valid[2 * i + j] = true;
    }
  }
  return out;
}

/// e_a e_b e_c x = y with b and c meeting at m: |e_a^-1 y - m| = |x - m| fixes a; then b and c
/// turn x onto e_a^-1 y about m (subproblem 2).
Placements PlaceIntersectBC(const JointScrew& a, const JointScrew& b, const JointScrew& c,
                            const Vector3d& m, const Vector3d& x, const Vector3d& y) {
  Placements out;
  const subproblem::Angles qa =
      subproblem::RotationToDistance(-a.h, y - a.p, m - a.p, (x - m).norm());
  for (int i = 0; i < qa.count; ++i) {
    const Vector3d y_a = a.MovePoint(-qa.value[i], y);
    const subproblem::AnglePairs bc = subproblem::TwoRotations(b.h, c.h, x - m, y_a - m);
    for (int j = 0; j < bc.count; ++j) {
      out.q[2 * i + j] = {qa.value[i], bc.value[j][0], bc.value[j][1]};
      out.valid[2 * i + j] = true;
    }
  }
  return out;
}

/// Joints a, b, c (three consecutive screws) placing x at y, by the structure's positioning.
class Positioner {
 public:
  Positioner(Positioning positioning, const JointScrew& a, const JointScrew& b, const JointScrew& c)
      : reversed_(positioning == Positioning::kParallelAB ||
                  positioning == Positioning::kIntersectAB),
        intersect_(positioning == Positioning::kIntersectBC ||
                   positioning == Positioning::kIntersectAB) {
    // e_a e_b e_c x = y is e_c' e_b' e_a' y = x on the reversed screws.
    a_ = reversed_ ? c.Reversed() : a;
    b_ = reversed_ ? b.Reversed() : b;
    c_ = reversed_ ? a.Reversed() : c;
    if (intersect_) meet_ = MeetingPoint(b_, c_);
  }

  Placements Place(const Vector3d& x, const Vector3d& y) const {
    const Vector3d& from = reversed_ ? y : x;
    const Vector3d& to = reversed_ ? x : y;
    Placements out = intersect_ ? PlaceIntersectBC(a_, b_, c_, meet_, from, to)
                                : PlaceParallelBC(a_, b_, c_, from, to);
    if (reversed_) {
      for (Joints3& q : out.q) std::swap(q[0], q[2]);
    }
    return out;
  }

 private:
  bool reversed_;   // an AB positioning, solved as BC on the reversed triple.
  bool intersect_;  // b and c meet (else they are parallel).
  JointScrew a_, b_, c_;
  Vector3d meet_ = Vector3d::Zero();
};

/// R_a R_b R_c = M for three axes through one point: a and b turn h_c onto M h_c (subproblem 2),
/// then c turns the rest.
void Orient(const JointScrew& a, const JointScrew& b, const JointScrew& c, const Matrix3d& M,
            const Joints3& q123, std::vector<Joints6>* out) {
  const subproblem::AnglePairs ab = subproblem::TwoRotations(a.h, b.h, c.h, M * c.h);
  const Vector3d x = Perpendicular(c.h);
  for (int i = 0; i < ab.count; ++i) {
    const Matrix3d R_ab = Rotation(a, ab.value[i][0]) * Rotation(b, ab.value[i][1]);
    const double qc = subproblem::RotationAngle(c.h, x, R_ab.transpose() * M * x);
    out->push_back({q123[0], q123[1], q123[2], ab.value[i][0], ab.value[i][1], qc});
  }
}

Matrix3d Rotation123(const std::vector<JointScrew>& s, const Joints3& q) {
  return Rotation(s[0], q[0]) * Rotation(s[1], q[1]) * Rotation(s[2], q[2]);
}

void SolveSphericalWrist(const Structure& structure, const std::vector<JointScrew>& s,
                         const Eigen::Isometry3d& G, std::vector<Joints6>* out) {
  const Vector3d w = MeetingPoint(s[3], s[4], s[5]);
  const Positioner positioner(structure.positioning, s[0], s[1], s[2]);
  const Placements placements = positioner.Place(w, G * w);
  for (int k = 0; k < 4; ++k) {
    if (!placements.valid[k]) continue;
    const Matrix3d M = Rotation123(s, placements.q[k]).transpose() * G.linear();
    Orient(s[3], s[4], s[5], M, placements.q[k], out);
  }
}

/// Joints 2-4 parallel (direction h2), 5 and 6 meeting at p6. Their product is a planar motion:
/// it keeps every point's height along h2 and turns about h2 by theta = q2 + q3 + q4 (signed).
void SolveThreeParallel(const std::vector<JointScrew>& s, const Eigen::Isometry3d& G,
                        std::vector<Joints6>* out) {
  const Vector3d p6 = MeetingPoint(s[4], s[5]);
  const Vector3d& h2 = s[1].h;
  const Matrix3d& R = G.linear();
  // Height of the wrist point: h2 . (e1^-1 G p6) = h2 . p6 fixes q1.
  const subproblem::Angles q1s =
      subproblem::RotationToHeight(-s[0].h, h2, G * p6 - s[0].p, h2.dot(p6) - h2.dot(s[0].p));
  const double sign3 = s[2].h.dot(h2) > 0 ? 1.0 : -1.0, sign4 = s[3].h.dot(h2) > 0 ? 1.0 : -1.0;
  const Vector3d x2 = Perpendicular(h2);
  const Vector3d& p4 = s[3].p;
  const Vector3d c0 = s[1].p + h2.dot(p4 - s[1].p) * h2;  // on axis 2 at the height of p4.
  for (int i = 0; i < q1s.count; ++i) {
    const double q1 = q1s.value[i];
    const Matrix3d R1 = Rotation(s[0], q1);
    // Height of the tool axis: h2 . (R5 h6) = h2 . (R1^T R h6) fixes q5.
    const subproblem::Angles q5s =
        subproblem::RotationToHeight(s[4].h, h2, s[5].h, h2.dot(R1.transpose() * R * s[5].h));
    for (int j = 0; j < q5s.count; ++j) {
      const double q5 = q5s.value[j];
      const Matrix3d R5 = Rotation(s[4], q5);
      // R6 (R^T R1 h2) = R5^T h2, because R2 R3 R4 keeps h2.
      const double q6 =
          subproblem::RotationAngle(s[5].h, R.transpose() * R1 * h2, R5.transpose() * h2);
      const Matrix3d R234 = R1.transpose() * R * Rotation(s[5], q6).transpose() * R5.transpose();
      const double theta = subproblem::RotationAngle(h2, x2, R234 * x2);
      // e2 e3 p4 = e1^-1 G e6^-1 e5^-1 p4: a planar two-link placement.
      const Vector3d y = s[0].MovePoint(-q1, G * s[5].MovePoint(-q6, s[4].MovePoint(-q5, p4)));
      const subproblem::Angles q3s = subproblem::RotationToDistance(
          s[2].h, p4 - s[2].p, c0 - s[2].p, DistanceFromAxis(s[1], y));
      for (int k = 0; k < q3s.count; ++k) {
        const double q3 = q3s.value[k];
        const Vector3d z = s[2].MovePoint(q3, p4);
        const double q2 = subproblem::RotationAngle(h2, z - s[1].p, y - s[1].p);
        const double q4 = sign4 * (theta - q2 - sign3 * q3);
        out->push_back({q1, q2, q3, std::remainder(q4, 2 * kPi), q5, q6});
      }
    }
  }
}

/// Joints 4 and 5 meet at w45, which joint 6 moves: for each q6, joints 1-3 place w45 at
/// G e6^-1 w45 and R4 R5 must equal M = R123^T R R6^T, which needs h4 . M h5 = h4 . h5. The
/// search follows that residual over a turn of joint 6, per placement branch.
class WristPairSearch {
 public:
  WristPairSearch(const Structure& structure, const std::vector<JointScrew>& s,
                  const Eigen::Isometry3d& G)
      : s_(s),
        G_(G),
        positioner_(structure.positioning, s[0], s[1], s[2]),
        w45_(MeetingPoint(s[3], s[4])) {}

  struct Sample {
    Placements placements;
    std::array<double, 4> residual{};
  };

  Sample Evaluate(double q6) const {
    Sample sample;
    sample.placements = positioner_.Place(w45_, G_ * s_[5].MovePoint(-q6, w45_));
    const Matrix3d R_R6T = G_.linear() * Rotation(s_[5], q6).transpose();
    for (int k = 0; k < 4; ++k) {
      if (!sample.placements.valid[k]) continue;
      const Matrix3d M = Rotation123(s_, sample.placements.q[k]).transpose() * R_R6T;
      sample.residual[k] = s_[3].h.dot(M * s_[4].h) - s_[3].h.dot(s_[4].h);
    }
    return sample;
  }

  /// The full solution at a root q6 of branch k; false when the branch vanished there.
  bool Finish(double q6, int k, std::vector<Joints6>* out) const {
    const Sample sample = Evaluate(q6);
    if (!sample.placements.valid[k]) return false;
    const Joints3& q = sample.placements.q[k];
    const Matrix3d M =
        Rotation123(s_, q).transpose() * G_.linear() * Rotation(s_[5], q6).transpose();
    const double q4 = subproblem::RotationAngle(s_[3].h, s_[4].h, M * s_[4].h);
    const Vector3d x = Perpendicular(s_[4].h);
    const double q5 =
        subproblem::RotationAngle(s_[4].h, x, Rotation(s_[3], q4).transpose() * M * x);
    out->push_back({q[0], q[1], q[2], q4, q5, q6});
    return true;
  }

  /// Illinois false position between samples of opposite sign on branch k.
  double Refine(int k, double a, double fa, double b, double fb) const {
    for (int iteration = 0; iteration < 60 && std::abs(b - a) > 1e-13; ++iteration) {
      const double c = b - fb * (b - a) / (fb - fa);
      const Sample sample = Evaluate(c);
      if (!sample.placements.valid[k]) break;
      const double fc = sample.residual[k];
      if (fc == 0.0) return c;
      if ((fc > 0) != (fb > 0)) {
        a = b;
        fa = fb;
      } else {
        fa *= 0.5;
      }
      b = c;
      fb = fc;
    }
    return b;
  }

  /// Where branch k starts or stops existing between a (valid) and b (not): the last valid q6.
  double BranchEnd(int k, double a, double b) const {
    for (int iteration = 0; iteration < 50; ++iteration) {
      const double middle = 0.5 * (a + b);
      (Evaluate(middle).placements.valid[k] ? a : b) = middle;
    }
    return a;
  }

  /// A root of branch k between a and b, when their residuals differ in sign.
  void RootBetween(int k, double a, double fa, double b, double fb,
                   std::vector<Joints6>* out) const {
    if ((fa > 0) != (fb > 0)) Finish(std::remainder(Refine(k, a, fa, b, fb), 2 * kPi), k, out);
  }

  /// Where |residual| of branch k dips towards zero between samples a and b without changing
  /// sign at them: two roots close together (or a double root) hide there. Golden-section search
  /// for the dip's bottom, then a root on each side if it crosses zero.
  void RootsInDip(int k, double a, double fa, double b, double fb, double sign,
                  std::vector<Joints6>* out) const {
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = a, hi = b;
    double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
    auto value = [&](double t, bool* valid) {
      const Sample sample = Evaluate(t);
      *valid = sample.placements.valid[k];
      return sign * sample.residual[k];
    };
    bool valid1 = false, valid2 = false;
    double f1 = value(x1, &valid1), f2 = value(x2, &valid2);
    for (int iteration = 0; iteration < 40 && valid1 && valid2; ++iteration) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - ratio * (hi - lo);
        f1 = value(x1, &valid1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + ratio * (hi - lo);
        f2 = value(x2, &valid2);
      }
      if (std::min(f1, f2) <= 0) break;
    }
    if (!valid1 || !valid2) return;
    const double bottom = f1 < f2 ? x1 : x2, f_bottom = sign * std::min(f1, f2);
    if (std::abs(f_bottom) < 1e-12) {
      Finish(bottom, k, out);
      return;
    }
    RootBetween(k, a, fa, bottom, f_bottom, out);
    RootBetween(k, bottom, f_bottom, b, fb, out);
  }

  /// Branch k from a valid sample to where it ends: the residual is steep there (the branch meets
  /// its sibling at a tangency) and may cross zero several times, so it is sampled again, closer
  /// and closer towards the end, and each crossing or dip is refined.
  void ScanToEnd(int k, double valid, double end, std::vector<Joints6>* out) const {
    constexpr int kSubsamples = 24;
    std::array<double, kSubsamples + 1> t{}, f{};
    int count = 0;
    for (int j = 0; j <= kSubsamples; ++j) {
      const double fraction = 1.0 - static_cast<double>(j) / kSubsamples;
      const double at = end + (valid - end) * fraction * fraction;
      const Sample sample = Evaluate(at);
      if (!sample.placements.valid[k]) continue;
      t[count] = at;
      f[count++] = sample.residual[k];
    }
    // The samples run from `valid` towards `end`, down or up: neither false position nor the
    // golden section needs its interval in increasing order.
    for (int j = 0; j + 1 < count; ++j) {
      if ((f[j] > 0) != (f[j + 1] > 0)) {
        RootBetween(k, t[j], f[j], t[j + 1], f[j + 1], out);
      } else if (j > 0 && (f[j - 1] > 0) == (f[j] > 0) && std::abs(f[j]) <= std::abs(f[j - 1]) &&
                 std::abs(f[j]) <= std::abs(f[j + 1])) {
        RootsInDip(k, t[j - 1], f[j - 1], t[j + 1], f[j + 1], f[j] > 0 ? 1.0 : -1.0, out);
      }
    }
  }

  /// True when three equally spaced residuals of one sign curve towards zero so that the
  /// parabola through them comes at least halfway to zero near the middle one: two roots may
  /// hide between the samples.
  static bool DipsTowardZero(double before, double f, double after) {
    if ((before > 0) != (f > 0) || (f > 0) != (after > 0)) return false;
    const double sign = f > 0 ? 1.0 : -1.0;
    const double curvature = sign * (after - 2 * f + before);
    if (curvature <= 0) return false;
    const double offset = sign * (before - after) / (2 * curvature);  // in samples.
    const double bottom = sign * f - (after - before) * (after - before) / (8 * curvature);
    return std::abs(offset) <= 1.5 && bottom < 0.5 * sign * f;
  }

  void Run(int samples, std::vector<Joints6>* out) const {
    std::vector<Sample> grid(samples + 1);
    std::vector<double> q6(samples + 1);
    for (int i = 0; i <= samples; ++i) {
      q6[i] = -kPi + 2 * kPi * i / samples;
      grid[i] = i < samples ? Evaluate(q6[i]) : grid[0];
    }
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < samples; ++i) {
        const bool here = grid[i].placements.valid[k], there = grid[i + 1].placements.valid[k];
        const double f = grid[i].residual[k], f_next = grid[i + 1].residual[k];
        if (here && there) {
          RootBetween(k, q6[i], f, q6[i + 1], f_next, out);
          const int previous = i == 0 ? samples - 1 : i - 1;
          if (grid[previous].placements.valid[k] &&
              DipsTowardZero(grid[previous].residual[k], f, f_next)) {
            const double a = i == 0 ? q6[0] - 2 * kPi / samples : q6[i - 1];
            RootsInDip(k, a, grid[previous].residual[k], q6[i + 1], f_next, f > 0 ? 1.0 : -1.0,
                       out);
          }
        } else if (here || there) {
          // The branch ends between the samples, where it joins its sibling: a root may lie
          // between the valid sample and that end.
          const double valid = here ? q6[i] : q6[i + 1], invalid = here ? q6[i + 1] : q6[i];
          const double end = BranchEnd(k, valid, invalid);
          // From one sample further back when it is valid: roots near the end may lie on
          // either side of the last sample.
          const int back = here ? (i == 0 ? samples - 1 : i - 1) : (i + 2) % samples;
          const double step = 2 * kPi / samples;
          const double from =
              grid[back].placements.valid[k] ? (here ? valid - step : valid + step) : valid;
          if (Evaluate(end).placements.valid[k]) ScanToEnd(k, from, end, out);
        }
      }
    }
  }

 private:
  const std::vector<JointScrew>& s_;
  const Eigen::Isometry3d& G_;
  Positioner positioner_;
  Vector3d w45_;
};

std::optional<Positioning> PositioningOf(const JointScrew& a, const JointScrew& b,
                                         const JointScrew& c, double tolerance) {
  Vector3d m;
  if (AreParallel(b, c, tolerance) && !AreParallel(a, b, tolerance)) {
    return Positioning::kParallelBC;
  }
  if (Intersect(b, c, tolerance, &m) && DistanceFromAxis(a, m) > tolerance) {
    return Positioning::kIntersectBC;
  }
  if (AreParallel(a, b, tolerance) && !AreParallel(b, c, tolerance)) {
    return Positioning::kParallelAB;
  }
  if (Intersect(a, b, tolerance, &m) && DistanceFromAxis(c, m) > tolerance) {
    return Positioning::kIntersectAB;
  }
  return std::nullopt;
}

std::optional<Structure> Fits(Family family, const std::vector<JointScrew>& s, double tolerance) {
  Vector3d m;
  Structure structure;
  structure.family = family;
  if (family == Family::kThreeParallel) {
    const bool fits = AreParallel(s[1], s[2], tolerance) && AreParallel(s[2], s[3], tolerance) &&
                      Intersect(s[4], s[5], tolerance, &m) && !AreParallel(s[0], s[1], tolerance) &&
                      !AreParallel(s[4], s[1], tolerance);
    return fits ? std::optional<Structure>(structure) : std::nullopt;
  }
  const std::optional<Positioning> positioning = PositioningOf(s[0], s[1], s[2], tolerance);
  if (!positioning) return std::nullopt;
  structure.positioning = *positioning;
  const bool fits = family == Family::kSphericalWrist ? MeetAtPoint(s[3], s[4], s[5], tolerance, &m)
                                                      : Intersect(s[3], s[4], tolerance, &m);
  return fits ? std::optional<Structure>(structure) : std::nullopt;
}

std::vector<JointScrew> ReversedScrews(const std::vector<JointScrew>& s) {
  std::vector<JointScrew> out;
  for (auto it = s.rbegin(); it != s.rend(); ++it) out.push_back(it->Reversed());
  return out;
}

}  // namespace

std::string Structure::Describe(const std::array<int, 6>& numbers) const {
  // Joint k (1-based) of the chain the solver works on is joint 7 - k of the six when reversed,
  // and numbers[] names that one in the arm.
  auto number = [&](int k) { return numbers[(reversed ? 7 - k : k) - 1]; };
  auto joints = [&](std::initializer_list<int> ks) {
    std::vector<int> arm;
    for (int k : ks) arm.push_back(number(k));
    std::sort(arm.begin(), arm.end());
    return absl::StrJoin(arm, ", ");
  };
  std::string positioning_text;
  switch (positioning) {
    case Positioning::kParallelBC:
      positioning_text = absl::StrCat(joints({2, 3}), " parallel");
      break;
    case Positioning::kIntersectBC:
      positioning_text = absl::StrCat(joints({2, 3}), " meeting");
      break;
    case Positioning::kParallelAB:
      positioning_text = absl::StrCat(joints({1, 2}), " parallel");
      break;
    case Positioning::kIntersectAB:
      positioning_text = absl::StrCat(joints({1, 2}), " meeting");
      break;
  }
  switch (family) {
    case Family::kSphericalWrist:
      return absl::StrCat("spherical wrist (joints ", joints({4, 5, 6}),
                          " meet), positioning by joints ", joints({1, 2, 3}), " with ",
                          positioning_text);
    case Family::kThreeParallel:
      return absl::StrCat("three parallel axes (joints ", joints({2, 3, 4}), "), joints ",
                          joints({5, 6}), " meeting");
    case Family::kWristPairSearch:
      return absl::StrCat("joints ", joints({4, 5}), " meeting, a 1D search over joint ", number(6),
                          ", positioning by joints ", joints({1, 2, 3}), " with ",
                          positioning_text);
  }
  return "?";
}

std::optional<Structure> Classify(const std::vector<JointScrew>& screws, double tolerance) {
  if (screws.size() != 6) return std::nullopt;
  const std::vector<JointScrew> reversed = ReversedScrews(screws);
  for (Family family :
       {Family::kSphericalWrist, Family::kThreeParallel, Family::kWristPairSearch}) {
    for (bool reverse : {false, true}) {
      std::optional<Structure> structure = Fits(family, reverse ? reversed : screws, tolerance);
      if (!structure) continue;
      structure->reversed = reverse;
      return structure;
    }
  }
  return std::nullopt;
}

void Solve(const Structure& structure, const ScrewChain& chain, const Eigen::Isometry3d& G,
           std::vector<Joints6>* out) {
  // Reversed: exp(-xi_6 q6) ... exp(-xi_1 q1) = G^-1, so the reversed screws solve G^-1 with the
  // joints in reverse order.
  const std::vector<JointScrew> s =
      structure.reversed ? ReversedScrews(chain.joints) : chain.joints;
  const Eigen::Isometry3d target = structure.reversed ? G.inverse() : G;
  const size_t first = out->size();
  switch (structure.family) {
    case Family::kSphericalWrist:
      SolveSphericalWrist(structure, s, target, out);
      break;
    case Family::kThreeParallel:
      SolveThreeParallel(s, target, out);
      break;
    case Family::kWristPairSearch:
      WristPairSearch(structure, s, target).Run(structure.search_samples, out);
      break;
  }
  if (structure.reversed) {
    for (size_t i = first; i < out->size(); ++i) std::reverse((*out)[i].begin(), (*out)[i].end());
  }
}

}  // namespace designate::kinematics::closed_form
