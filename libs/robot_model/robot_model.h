#pragma once

// The kinematic tree of a robot: links joined by joints, as a URDF describes it, with forward
// kinematics for any link. No transport, no file formats: urdf_parser.h builds one from a URDF.
//
// Frames: every link L has a frame L (the URDF link frame). A joint J between parent link P and
// child link C has a joint frame J fixed in P at X_PJ (the URDF <origin>); at position q the child
// frame is X_PC(q) = X_PJ * X_JC(q), where X_JC is a rotation by q about axis_J (revolute,
// continuous) or a translation by q along axis_J (prismatic). The root link's frame is frame R,
// the frame every CalcLinkPoses() result is expressed in.
//
// Units: metres, radians, seconds (SI), as in URDF.
//
// Positions: q holds one entry per *actuated* joint: every revolute, continuous and prismatic joint
// that is not a mimic joint, in the order of position_joint_indices(). Mimic joints follow their
// source: q_mimic = multiplier * q_source + offset.
//
// Thread safety: a RobotModel is immutable after Create(); const methods may be called from any
// number of threads.

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace designate::robot_model {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

absl::string_view JointTypeName(JointType type);

/// Position, velocity and effort limits of a joint, as declared in the URDF. Continuous and fixed
/// joints have infinite position limits. A velocity or effort the URDF leaves out is infinite.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();    // rad or m.
  double upper = std::numeric_limits<double>::infinity();     // rad or m.
  double velocity = std::numeric_limits<double>::infinity();  // rad/s or m/s.
  double effort = std::numeric_limits<double>::infinity();    // N*m or N.
};

/// A joint that copies another: q = multiplier * q_source + offset.
struct Mimic {
  int source_joint = -1;  // index into RobotModel::joints().
  double multiplier = 1.0;
  double offset = 0.0;  // rad or m.
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  // index into RobotModel::links().
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link frame.
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       // unit axis, joint frame.
  JointLimits limits;
  std::optional<Mimic> mimic;
  int position_index = -1;  // index into q for actuated joints; -1 for fixed and mimic joints.

  bool is_movable() const { return type != JointType::kFixed; }
};

/// One collision shape of a link, posed at X_LG in the link frame. Meshes keep only their file
/// name: the files are not loaded (they are often missing), and users fall back to a capsule.
struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // m, full edge lengths (kBox).
  double radius = 0.0;                                 // m (kCylinder, kSphere).
  double length = 0.0;                                 // m, along the shape's z (kCylinder).
  std::string mesh_filename;                           // (kMesh)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct Link {
  std::string name;
  int parent_joint = -1;          // -1 for the root link.
  std::vector<int> child_joints;  // indices into RobotModel::joints().
  std::vector<CollisionShape> collisions;
};

class RobotModel {
 public:
  /// Builds a model from its links and joints (indices into each other as documented on Link and
  /// Joint; position_index and child_joints/parent_joint are filled in here). INVALID_ARGUMENT
  /// naming the element when: a name repeats, a joint names a link that does not exist, a link is
  /// the child of two joints, there is no root or more than one, the joints form a cycle, a value
  /// is not finite, an axis is zero, lower > upper, or a mimic joint follows a fixed joint or
  /// forms a cycle.
  static absl::StatusOr<RobotModel> Create(std::string name, std::vector<Link> links,
                                           std::vector<Joint> joints);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(index); }
  const Joint& joint(int index) const { return joints_.at(index); }
  int root_link() const { return root_link_; }

  /// Index of a link or joint by name; NOT_FOUND naming it otherwise.
  absl::StatusOr<int> FindLink(absl::string_view name) const;
  absl::StatusOr<int> FindJoint(absl::string_view name) const;
  bool HasLink(absl::string_view name) const { return link_index_.contains(std::string(name)); }

  /// Actuated joints, in q order.
  int num_positions() const { return static_cast<int>(position_joints_.size()); }
  const std::vector<int>& position_joint_indices() const { return position_joints_; }
  std::vector<std::string> PositionNames() const;

  /// q = 0 clamped into each joint's limits (a joint whose range excludes 0 starts at its bound).
  Eigen::VectorXd DefaultPositions() const;

  /// OK when q has num_positions() finite entries; INVALID_ARGUMENT naming the first bad one.
  absl::Status ValidatePositions(const Eigen::VectorXd& q) const;

  /// Writes named positions into q (which must already have num_positions() entries). Unknown
  /// names: NOT_FOUND; mimic or fixed joints: INVALID_ARGUMENT; NaN: INVALID_ARGUMENT.
  absl::Status SetNamedPositions(const std::vector<std::string>& names,
                                 const std::vector<double>& values, Eigen::VectorXd* q) const;

  /// The position of any movable joint at q (mimic joints computed from their source).
  double JointPosition(int joint_index, const Eigen::VectorXd& q) const;

  /// X_PC(q) of one joint: its child link frame in its parent link frame.
  Eigen::Isometry3d CalcJointTransform(int joint_index, const Eigen::VectorXd& q) const;

  /// X_RL for every link L (R = root link frame), indexed like links(). q must have
  /// num_positions() entries (checked in every build: a wrong size aborts).
  std::vector<Eigen::Isometry3d> CalcLinkPoses(const Eigen::VectorXd& q) const;

  /// X_RL of one link; the link index and q's size are checked as CalcLinkPoses checks q.
  Eigen::Isometry3d CalcLinkPose(int link_index, const Eigen::VectorXd& q) const;

  /// X_AB: frame of link B in the frame of link A.
  Eigen::Isometry3d CalcRelativePose(int link_a, int link_b, const Eigen::VectorXd& q) const;

  /// Every joint, each after the joint above its parent link (the order CalcLinkPoses walks).
  const std::vector<int>& topological_joints() const { return topological_joints_; }

  /// Joints from the root down to `link_index`, root first.
  std::vector<int> JointsFromRoot(int link_index) const;

 private:
  RobotModel() = default;
  absl::Status Index();
  absl::Status CheckTree() const;
  absl::Status CheckValues() const;
  absl::Status CheckMimics() const;
  void OrderTopologically();

  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::unordered_map<std::string, int> link_index_;
  std::unordered_map<std::string, int> joint_index_;
  std::vector<int> position_joints_;
  std::vector<int> topological_joints_;  // every joint, each after its parent link's joint.
  int root_link_ = -1;
};

}  // namespace designate::robot_model
