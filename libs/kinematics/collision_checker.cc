#include "libs/kinematics/collision_checker.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "libs/geometry/guarded.h"
#include "libs/geometry/primitive_shape.h"
#include "libs/geometry/rigid_transform.h"
#include "libs/kinematics/voxel_blocks.h"
#include "libs/robot_model/padded_shape.h"

namespace designate::kinematics {
namespace {

using robot_model::CollisionShape;
using robot_model::Joint;
using robot_model::Link;
using robot_model::RobotModel;
using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;
using geometry::PrimitiveShape;

constexpr double kAlwaysCollidingShare = 0.95;

struct Shape {
  Geometry geometry;         // FCL's, for the exact tests.
  PrimitiveShape primitive;  // the same shape, for the fast bounds.
  Eigen::Isometry3d X_LG;
  double extent;                                        // farthest point from the link origin, m.
  double bounding_radius = primitive.BoundingRadius();  // farthest point from the shape's centre.
};

/// FCL's geometry for a shape, for the exact tests.
Geometry FclGeometry(const PrimitiveShape& shape) {
  switch (shape.kind) {
    case PrimitiveShape::Kind::kBox:
      return std::make_shared<fcl::Boxd>(2 * shape.half_size);
    case PrimitiveShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, 2 * shape.half_length);
    case PrimitiveShape::Kind::kSphere:
      return std::make_shared<fcl::Sphered>(shape.radius);
    case PrimitiveShape::Kind::kCapsule:
      return std::make_shared<fcl::Capsuled>(shape.radius, 2 * shape.half_length);
  }
  return nullptr;
}

Shape ToShape(const RobotModel& model, const Link& link, const CollisionShape& shape,
              const CollisionOptions& options) {
  const robot_model::PaddedShape padded =
      robot_model::PadShape(model, link, shape, options.padding_m, options.mesh_capsule_radius_m);
  return {FclGeometry(padded.shape), padded.shape, padded.X_LG,
          padded.X_LG.translation().norm() + padded.shape.BoundingRadius()};
}

/// What lies on the tree path from one link to every other: the movable joints on it, and
/// whether an arm joint is among them. One walk of the tree, so all pairs cost O(links^2).
struct PathsFrom {
  std::vector<int> movable;       // per link.
  std::vector<bool> through_arm;  // per link.
};

PathsFrom WalkFrom(const RobotModel& model, const std::vector<bool>& is_arm_joint, int from) {
  const size_t n = model.links().size();
  PathsFrom paths{std::vector<int>(n, -1), std::vector<bool>(n, false)};
  std::vector<int> stack = {from};
  paths.movable[from] = 0;
  auto visit = [&](int link, int joint, int next) {
    if (paths.movable[next] >= 0) return;
    paths.movable[next] = paths.movable[link] + (model.joint(joint).is_movable() ? 1 : 0);
    paths.through_arm[next] = paths.through_arm[link] || is_arm_joint[joint];
    stack.push_back(next);
  };
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    const Link& here = model.link(link);
    if (here.parent_joint >= 0) {
      visit(link, here.parent_joint, model.joint(here.parent_joint).parent_link);
    }
    for (int joint : here.child_joints) visit(link, joint, model.joint(joint).child_link);
  }
  return paths;
}

}  // namespace

absl::Status CollisionOptions::Validate() const {
  if (!std::isfinite(padding_m) || padding_m < 0 || !std::isfinite(mesh_capsule_radius_m) ||
      mesh_capsule_radius_m <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("padding_m must be >= 0 and mesh_capsule_radius_m > 0, got ", padding_m,
                     " and ", mesh_capsule_radius_m));
  }
  if (always_colliding_samples < 0) {
    return absl::InvalidArgumentError("always_colliding_samples must be >= 0");
  }
  return absl::OkStatus();
}

absl::Status Environment::Validate() const {
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("voxel resolution must be > 0, got ", resolution_m));
  }
  if (!allowed_center_B.allFinite() || !std::isfinite(allowed_radius_m) || allowed_radius_m < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "allowed zone centre must be finite and its radius >= 0, got allowed_zone_radius_m ",
        allowed_radius_m));
  }
  const double reach = VoxelBlocks::MaxReach(resolution_m);
  for (size_t i = 0; i < voxel_centers_B.size(); ++i) {
    if (!voxel_centers_B[i].allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat("voxel ", i, " has a centre that is not finite"));
    }
    if (voxel_centers_B[i].cwiseAbs().maxCoeff() > reach) {
      return absl::InvalidArgumentError(absl::StrCat(
          "voxel ", i, " lies ", voxel_centers_B[i].cwiseAbs().maxCoeff(),
          " m from the arm base; at resolution ", resolution_m, " m the limit is ", reach, " m"));
    }
  }
  return absl::OkStatus();
}

std::string Contact::Describe() const {
  if (link_b.empty()) return link_a;
  return absl::StrCat(link_a, " with ", link_b);
}

struct CollisionChecker::Impl {
  using Poses = std::vector<Eigen::Isometry3d>;  // X_BG of every shape, link by link.

  /// A robot to be built by the steps of Create().
  Impl(RobotModel model_in, ArmKinematics arm_in, double padding, Eigen::VectorXd q)
      : model(std::move(model_in)),
        arm(std::move(arm_in)),
        padding_m(padding),
        q_model(std::move(q)) {}
  /// The robot `built` made (its shapes, pairs and indexes), in a scene of its own: the
  /// environment and PlaceFixedParts() are still to come.
  Impl(const Impl& built, Eigen::VectorXd q)
      : model(built.model),
        arm(built.arm),
        padding_m(built.padding_m),
        q_model(std::move(q)),
        arm_positions(built.arm_positions),
        shapes(built.shapes),
        moves_with_arm(built.moves_with_arm),
        pairs(built.pairs),
        lever(built.lever),
        first_shape(built.first_shape),
        arm_moved_joints(built.arm_moved_joints),
        arm_moved_links(built.arm_moved_links) {}

  RobotModel model;
  ArmKinematics arm;
  double padding_m;
  Eigen::VectorXd q_model;
  std::vector<int> arm_positions;          // model position index of each arm joint.
  std::vector<std::vector<Shape>> shapes;  // per link.
  std::vector<bool> moves_with_arm;        // per link.
  std::vector<std::pair<int, int>> pairs;  // link pairs checked for self-collision.
  std::vector<double> lever;               // per arm joint, m.
  VoxelBlocks environment;
  std::shared_ptr<fcl::Boxd> voxel_box;  // one voxel, for the exact test.
  std::vector<int> first_shape;          // per link (and one past the last): its shapes in Poses.
  std::vector<int> arm_moved_joints;  // joints whose child link moves with the arm, parents first.
  std::vector<int> arm_moved_links;   // links that move with the arm and have shapes.
  std::vector<Eigen::Isometry3d> X_BL_fixed;  // every link at q_model.
  Poses placed_fixed;                         // every shape at q_model.

  // Building steps of Create(), in order.
  void AddShapes(const robot_model::KinematicChain& chain, const CollisionOptions& options);
  std::vector<std::pair<int, int>> CandidatePairs(const robot_model::KinematicChain& chain,
                                                  const CollisionOptions& options) const;
  /// Drops the pairs that collide in nearly every configuration: they overlap by construction.
  void KeepPairsThatCanSeparate(const std::vector<std::pair<int, int>>& candidates,
                                const CollisionOptions& options);
  /// For each arm joint, the farthest any downstream geometry can be from its origin.
  void CalcLeverArms(const robot_model::KinematicChain& chain);
  void AddEnvironment(const Environment& scene);
  /// Indexes the shapes and the joints Place() moves; needs AddShapes.
  void IndexMovingParts();
  /// Where q_model puts every link and shape; what Place() starts from.
  void PlaceFixedParts();
  /// Per model joint: whether it is one of the arm's.
  std::vector<bool> ArmJointFlags(const robot_model::KinematicChain& chain) const;

  /// Every shape at arm joints q. Only the links that move with the arm are placed again: the
  /// rest (a mobile robot's chassis, mast and sensors) stay where q_model put them.
  Poses Place(const Eigen::VectorXd& q) const {
    Eigen::VectorXd full = q_model;
    for (size_t i = 0; i < arm_positions.size(); ++i) full[arm_positions[i]] = q[i];
    std::vector<Eigen::Isometry3d> X_BL = X_BL_fixed;
    for (int j : arm_moved_joints) {
      const Joint& joint = model.joint(j);
      X_BL[joint.child_link] =
          geometry::Compose(X_BL[joint.parent_link], model.CalcJointTransform(j, full));
    }
    Poses placed = placed_fixed;
    for (int l : arm_moved_links) {
      for (size_t i = 0; i < shapes[l].size(); ++i) {
        placed[first_shape[l] + i] = geometry::Compose(X_BL[l], shapes[l][i].X_LG);
      }
    }
    return placed;
  }

  const Eigen::Isometry3d& X_BG(const Poses& placed, int link, size_t shape) const {
    return placed[first_shape[link] + shape];
  }

  static bool ExactlyCollide(const Geometry& a, const Eigen::Isometry3d& X_BA, const Geometry& b,
                             const Eigen::Isometry3d& X_BB) {
    // The geometry overload: no CollisionObject, whose construction computes a world AABB
    // that the narrow phase does not use.
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(a.get(), X_BA, b.get(), X_BB, request, result) > 0;
  }

  /// Links a and b at their placed poses: bounding spheres first, FCL where they overlap.
  bool LinksCollide(int a, int b, const Poses& placed) const {
    for (size_t i = 0; i < shapes[a].size(); ++i) {
      for (size_t k = 0; k < shapes[b].size(); ++k) {
        const Shape &shape_a = shapes[a][i], &shape_b = shapes[b][k];
        const Eigen::Isometry3d &X_BA = X_BG(placed, a, i), &X_BB = X_BG(placed, b, k);
        const double reach = shape_a.bounding_radius + shape_b.bounding_radius;
        if ((X_BA.translation() - X_BB.translation()).squaredNorm() > reach * reach) continue;
        if (ExactlyCollide(shape_a.geometry, X_BA, shape_b.geometry, X_BB)) {
          return true;
        }
      }
    }
    return false;
  }

  bool HitsEnvironment(int link, const Poses& placed) const {
    for (size_t i = 0; i < shapes[link].size(); ++i) {
      const Shape& shape = shapes[link][i];
      const Eigen::Isometry3d& X_BS = X_BG(placed, link, i);
      auto exact = [&](const Eigen::Vector3d& p_BoV_B) {
        Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();
        X_BV.translation() = p_BoV_B;
        return ExactlyCollide(shape.geometry, X_BS, voxel_box, X_BV);
      };
      if (environment.Touches(shape.primitive, X_BS, exact)) return true;
    }
    return false;
  }
};

void CollisionChecker::Impl::AddShapes(const robot_model::KinematicChain& chain,
                                       const CollisionOptions& options) {
  const int num_links = static_cast<int>(model.links().size());
  shapes.resize(num_links);
  for (int l = 0; l < num_links; ++l) {
    for (const CollisionShape& shape : model.link(l).collisions) {
      shapes[l].push_back(ToShape(model, model.link(l), shape, options));
    }
  }
  moves_with_arm = WalkFrom(model, ArmJointFlags(chain), model.root_link()).through_arm;
}

void CollisionChecker::Impl::IndexMovingParts() {
  first_shape.assign(1, 0);
  for (const std::vector<Shape>& link_shapes : shapes) {
    first_shape.push_back(first_shape.back() + static_cast<int>(link_shapes.size()));
  }
  arm_moved_joints.clear();
  for (int j : model.topological_joints()) {
    if (moves_with_arm[model.joint(j).child_link]) arm_moved_joints.push_back(j);
  }
  arm_moved_links.clear();
  for (int l = 0; l < static_cast<int>(shapes.size()); ++l) {
    if (moves_with_arm[l] && !shapes[l].empty()) arm_moved_links.push_back(l);
  }
}

void CollisionChecker::Impl::PlaceFixedParts() {
  X_BL_fixed = model.CalcLinkPoses(q_model);
  placed_fixed.assign(first_shape.back(), Eigen::Isometry3d::Identity());
  for (size_t l = 0; l < shapes.size(); ++l) {
    for (size_t i = 0; i < shapes[l].size(); ++i) {
      placed_fixed[first_shape[l] + i] = X_BL_fixed[l] * shapes[l][i].X_LG;
    }
  }
}

std::vector<bool> CollisionChecker::Impl::ArmJointFlags(
    const robot_model::KinematicChain& chain) const {
  std::vector<bool> is_arm_joint(model.joints().size(), false);
  for (int j : chain.movable_joints) is_arm_joint[j] = true;
  return is_arm_joint;
}

std::vector<std::pair<int, int>> CollisionChecker::Impl::CandidatePairs(
    const robot_model::KinematicChain& chain, const CollisionOptions& options) const {
  const int num_links = static_cast<int>(model.links().size());
  std::vector<std::vector<bool>> ignored(num_links, std::vector<bool>(num_links, false));
  for (const auto& [name_a, name_b] : options.ignored_pairs) {
    const absl::StatusOr<int> a = model.FindLink(name_a), b = model.FindLink(name_b);
    if (a.ok() && b.ok()) ignored[*a][*b] = ignored[*b][*a] = true;
  }
  const std::vector<bool> is_arm_joint = ArmJointFlags(chain);
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < num_links; ++a) {
    if (shapes[a].empty()) continue;
    const PathsFrom paths = WalkFrom(model, is_arm_joint, a);
    for (int b = a + 1; b < num_links; ++b) {
      if (shapes[b].empty() || ignored[a][b]) continue;
      // Rigid, adjacent, or a relative pose the arm does not change.
      if (paths.movable[b] <= 1 || !paths.through_arm[b]) continue;
      candidates.push_back({a, b});
    }
  }
  return candidates;
}

void CollisionChecker::Impl::KeepPairsThatCanSeparate(
    const std::vector<std::pair<int, int>>& candidates, const CollisionOptions& options) {
  std::vector<int> hits(candidates.size(), 0);
  std::mt19937 rng(options.seed);
  for (int sample = 0; sample < options.always_colliding_samples; ++sample) {
    const Poses placed = Place(arm.RandomPositions(rng));
    for (size_t p = 0; p < candidates.size(); ++p) {
      hits[p] += LinksCollide(candidates[p].first, candidates[p].second, placed);
    }
  }
  for (size_t p = 0; p < candidates.size(); ++p) {
    if (options.always_colliding_samples == 0 ||
        hits[p] < kAlwaysCollidingShare * options.always_colliding_samples) {
      pairs.push_back(candidates[p]);
    }
  }
}

void CollisionChecker::Impl::CalcLeverArms(const robot_model::KinematicChain& chain) {
  for (int j : chain.movable_joints) {
    if (model.joint(j).mimic) continue;  // not an arm position of its own.
    double longest = 0.0;
    for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
      const std::vector<int> path = model.JointsFromRoot(l);
      auto at = std::find(path.begin(), path.end(), j);
      if (at == path.end()) continue;  // link l is not downstream of joint j.
      double reach = 0.0;
      for (auto k = at + 1; k != path.end(); ++k) {
        const Joint& joint = model.joint(*k);
        reach += joint.X_PJ.translation().norm();
        if (joint.type == robot_model::JointType::kPrismatic) {
          reach += std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
        }
      }
      double extent = 0.0;
      for (const Shape& shape : shapes[l]) extent = std::max(extent, shape.extent);
      longest = std::max(longest, reach + extent);
    }
    lever.push_back(longest);
  }
}

void CollisionChecker::Impl::AddEnvironment(const Environment& scene) {
  const double size = scene.resolution_m;
  voxel_box = std::make_shared<fcl::Boxd>(size, size, size);
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(scene.voxel_centers_B.size());
  for (const Eigen::Vector3d& center : scene.voxel_centers_B) {
    if ((center - scene.allowed_center_B).norm() > scene.allowed_radius_m) kept.push_back(center);
  }
  environment = VoxelBlocks(kept, size);
}

absl::StatusOr<std::unique_ptr<CollisionChecker>> CollisionChecker::Create(
    const RobotModel& model, const robot_model::KinematicChain& chain, const ArmKinematics& arm,
    const Eigen::VectorXd& q_model, const Environment& environment,
    const CollisionOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (absl::Status s = environment.Validate(); !s.ok()) return s;
  if (absl::Status s = model.ValidatePositions(q_model); !s.ok()) return s;
  return geometry::Guarded("FCL", [&]() -> absl::StatusOr<std::unique_ptr<CollisionChecker>> {
    auto impl = std::make_unique<Impl>(model, arm, options.padding_m, q_model);
    for (int j : chain.movable_joints) {
      if (model.joint(j).position_index >= 0)
        impl->arm_positions.push_back(model.joint(j).position_index);
    }
    impl->AddShapes(chain, options);
    impl->IndexMovingParts();
    impl->PlaceFixedParts();
    impl->KeepPairsThatCanSeparate(impl->CandidatePairs(chain, options), options);
    impl->CalcLeverArms(chain);
    impl->AddEnvironment(environment);
    return std::unique_ptr<CollisionChecker>(new CollisionChecker(std::move(impl)));
  });
}

absl::StatusOr<std::unique_ptr<CollisionChecker>> CollisionChecker::WithScene(
    const Eigen::VectorXd& q_model, const Environment& environment) const {
  if (absl::Status s = environment.Validate(); !s.ok()) return s;
  if (absl::Status s = impl_->model.ValidatePositions(q_model); !s.ok()) return s;
  auto impl = std::make_unique<Impl>(*impl_, q_model);
  return geometry::Guarded("FCL", [&]() -> absl::StatusOr<std::unique_ptr<CollisionChecker>> {
    impl->PlaceFixedParts();
    impl->AddEnvironment(environment);
    return std::unique_ptr<CollisionChecker>(new CollisionChecker(std::move(impl)));
  });
}

CollisionChecker::CollisionChecker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CollisionChecker::~CollisionChecker() = default;

std::optional<Contact> CollisionChecker::FindContact(const Eigen::VectorXd& q) const {
  const ArmKinematics& arm = impl_->arm;
  for (int i = 0; i < arm.num_joints(); ++i) {
    if (!std::isfinite(q[i]) || q[i] < arm.lower()[i] - 1e-9 || q[i] > arm.upper()[i] + 1e-9) {
      return Contact{absl::StrCat(arm.joint_names()[i], " outside its limits (", q[i], ")"), ""};
    }
  }
  const Impl::Poses placed = impl_->Place(q);
  for (const auto& [a, b] : impl_->pairs) {
    if (impl_->LinksCollide(a, b, placed)) {
      return Contact{impl_->model.link(a).name, impl_->model.link(b).name};
    }
  }
  for (int l : impl_->arm_moved_links) {
    if (impl_->HitsEnvironment(l, placed)) return Contact{impl_->model.link(l).name, "environment"};
  }
  return std::nullopt;
}

Environment CollisionChecker::WithoutVoxelsOnTheArm(const Eigen::VectorXd& q,
                                                    const Environment& environment,
                                                    size_t* dropped) const {
  const Impl::Poses placed = impl_->Place(q);
  const double size = environment.resolution_m;
  const auto box = std::make_shared<fcl::Boxd>(size, size, size);
  const double voxel_radius = size * std::sqrt(3.0) / 2;
  Environment kept = environment;
  kept.voxel_centers_B.clear();
  const auto on_the_arm = [&](const Eigen::Vector3d& p_BoV_B) {
    Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();
    X_BV.translation() = p_BoV_B;
    for (int l : impl_->arm_moved_links) {
      for (size_t i = 0; i < impl_->shapes[l].size(); ++i) {
        const Shape& shape = impl_->shapes[l][i];
        const Eigen::Isometry3d& X_BS = impl_->X_BG(placed, l, i);
        if ((X_BS.translation() - p_BoV_B).norm() > shape.bounding_radius + voxel_radius) continue;
        if (Impl::ExactlyCollide(shape.geometry, X_BS, box, X_BV)) return true;
      }
    }
    return false;
  };
  geometry::Guarded("FCL", [&]() -> absl::Status {
    for (const Eigen::Vector3d& center : environment.voxel_centers_B) {
      if (!on_the_arm(center)) kept.voxel_centers_B.push_back(center);
    }
    return absl::OkStatus();
  }).IgnoreError();
  if (dropped != nullptr)
    *dropped = environment.voxel_centers_B.size() - kept.voxel_centers_B.size();
  return kept;
}

double CollisionChecker::MotionBound(const Eigen::VectorXd& dq) const {
  double bound = 0.0;
  for (int i = 0; i < dq.size(); ++i) {
    bound += std::abs(dq[i]) * (impl_->arm.is_prismatic(i) ? 1.0 : impl_->lever[i]);
  }
  return bound;
}

double CollisionChecker::GeometryReach() const {
  if (impl_->lever.empty()) return 0.0;
  // lever[0] is the farthest downstream geometry from the first joint's origin; a prismatic first
  // joint carries it up to its stroke farther.
  const ArmKinematics& arm = impl_->arm;
  const double stroke =
      arm.is_prismatic(0) ? std::max(std::abs(arm.lower()[0]), std::abs(arm.upper()[0])) : 0.0;
  return impl_->lever[0] + stroke;
}

double CollisionChecker::padding_m() const { return impl_->padding_m; }

std::vector<std::pair<std::string, std::string>> CollisionChecker::CheckedPairs() const {
  std::vector<std::pair<std::string, std::string>> names;
  for (const auto& [a, b] : impl_->pairs) {
    names.emplace_back(impl_->model.link(a).name, impl_->model.link(b).name);
  }
  return names;
}

}  // namespace designate::kinematics
