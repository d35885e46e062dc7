#include "libs/robot_model/urdf_parser.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "libs/robot_model/urdf_limits.h"

namespace designate::robot_model {
namespace {

/// Collects console_bridge errors while installed (RAII), so urdfdom's reasons reach the status.
class CapturedUrdfdomErrors final : public console_bridge::OutputHandler {
 public:
  CapturedUrdfdomErrors() { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfdomErrors() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedUrdfdomErrors(const CapturedUrdfdomErrors&) = delete;
  CapturedUrdfdomErrors& operator=(const CapturedUrdfdomErrors&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_.push_back(text);
  }
  std::string Joined() const {
    return errors_.empty() ? "urdfdom rejected it without a reason" : absl::StrJoin(errors_, "; ");
  }

 private:
  std::vector<std::string> errors_;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  // urdfdom builds the quaternion from the rpy text; a NaN there stays NaN and is caught by
  // RobotModel::Create.
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

double PositiveOrInfinity(double value) {
  return value > 0.0 ? value : std::numeric_limits<double>::infinity();
}

absl::StatusOr<JointType> ToJointType(const urdf::Joint& joint) {
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return JointType::kFixed;
    case urdf::Joint::REVOLUTE:
      return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::kContinuous;
    case urdf::Joint::PRISMATIC:
      return JointType::kPrismatic;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("joint '", joint.name,
                       "': only fixed, revolute, continuous and prismatic joints are "
                       "supported (floating and planar joints are not)"));
  }
}

std::optional<CollisionShape> ToShape(const urdf::Collision& collision) {
  if (!collision.geometry) return std::nullopt;
  CollisionShape shape;
  shape.X_LG = ToIsometry(collision.origin);
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kBox;
      shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kCylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      shape.kind = CollisionShape::Kind::kSphere;
      shape.radius = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kMesh;
      shape.mesh_filename = mesh.filename;
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
  }
  return shape;
}

Link ToLink(const urdf::Link& urdf_link) {
  Link link;
  link.name = urdf_link.name;
  for (const auto& collision : urdf_link.collision_array) {
    if (collision) {
      if (std::optional<CollisionShape> shape = ToShape(*collision)) {
        link.collisions.push_back(*shape);
      }
    }
  }
  return link;
}

absl::StatusOr<Joint> ToJoint(const urdf::Joint& urdf_joint,
                              const std::unordered_map<std::string, int>& link_index) {
  Joint joint;
  joint.name = urdf_joint.name;
  absl::StatusOr<JointType> type = ToJointType(urdf_joint);
  if (!type.ok()) return type.status();
  joint.type = *type;
  auto parent = link_index.find(urdf_joint.parent_link_name);
  auto child = link_index.find(urdf_joint.child_link_name);
  if (parent == link_index.end() || child == link_index.end()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "joint '", joint.name, "' names unknown ", parent == link_index.end() ? "parent" : "child",
        " link '",
        parent == link_index.end() ? urdf_joint.parent_link_name : urdf_joint.child_link_name,
        "'"));
  }
  joint.parent_link = parent->second;
  joint.child_link = child->second;
  joint.X_PJ = ToIsometry(urdf_joint.parent_to_joint_origin_transform);
  joint.axis_J = Eigen::Vector3d(urdf_joint.axis.x, urdf_joint.axis.y, urdf_joint.axis.z);
  if (urdf_joint.limits) {
    joint.limits.lower = urdf_joint.limits->lower;
    joint.limits.upper = urdf_joint.limits->upper;
    // URDF requires positive velocity and effort; urdfdom stores 0 when they are left out.
    joint.limits.velocity = PositiveOrInfinity(urdf_joint.limits->velocity);
    joint.limits.effort = PositiveOrInfinity(urdf_joint.limits->effort);
  }
  return joint;
}

absl::StatusOr<RobotModel> FromUrdfdom(const urdf::ModelInterface& urdf) {
  std::vector<Link> links;
  std::unordered_map<std::string, int> link_index;
  for (const auto& [name, link] : urdf.links_) {
    link_index.emplace(name, static_cast<int>(links.size()));
    links.push_back(ToLink(*link));
  }
  std::vector<Joint> joints;
  std::unordered_map<std::string, int> joint_index;
  for (const auto& [name, urdf_joint] : urdf.joints_) {
    absl::StatusOr<Joint> joint = ToJoint(*urdf_joint, link_index);
    if (!joint.ok()) return joint.status();
    joint_index.emplace(name, static_cast<int>(joints.size()));
    joints.push_back(*std::move(joint));
  }
  for (const auto& [name, urdf_joint] : urdf.joints_) {
    if (!urdf_joint->mimic) continue;
    auto source = joint_index.find(urdf_joint->mimic->joint_name);
    if (source == joint_index.end()) {
      return absl::InvalidArgumentError(absl::StrCat("joint '", name, "' mimics unknown joint '",
                                                     urdf_joint->mimic->joint_name, "'"));
    }
    joints[joint_index.at(name)].mimic =
        Mimic{source->second, urdf_joint->mimic->multiplier, urdf_joint->mimic->offset};
  }
  return RobotModel::Create(urdf.getName(), std::move(links), std::move(joints));
}

/// urdfdom reports malformed XML only as tinyxml's terse "Error document empty"; say where.
absl::Status CheckWellFormedXml(const TiXmlDocument& document) {
  if (!document.Error()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("URDF rejected: not well-formed XML (", document.ErrorDesc(), " at line ",
                   document.ErrorRow(), ", column ", document.ErrorCol(), ")"));
}

const char* ChildLinkAttribute(const TiXmlElement& joint, const char* tag) {
  const TiXmlElement* element = joint.FirstChildElement(tag);
  return element != nullptr ? element->Attribute("link") : nullptr;
}

/// Rejects joints that do not form a tree before urdfdom sees them: urdfdom holds its tree with
/// shared pointers, and a cycle leaks it (RobotModel::Create would catch the cycle, but only
/// after the leak). Elements urdfdom itself rejects (missing attributes) are left to it.
absl::Status CheckJointsFormATree(const TiXmlDocument& document) {
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return absl::OkStatus();
  std::unordered_map<std::string, std::string> parent_of;  // child link -> parent link.
  std::unordered_map<std::string, std::string> joint_of;   // child link -> joint name.
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const char* parent = ChildLinkAttribute(*joint, "parent");
    const char* child = ChildLinkAttribute(*joint, "child");
    if (name == nullptr || parent == nullptr || child == nullptr) continue;
    if (auto [it, inserted] = joint_of.emplace(child, name); !inserted) {
      return absl::InvalidArgumentError(
          absl::StrCat("URDF rejected: link '", child, "' is the child of two joints: '",
                       it->second, "' and '", name, "' (the joints do not form a tree)"));
    }
    parent_of.emplace(child, parent);
  }
  // With one parent per link, following parents from any link ends at a root unless it cycles.
  for (const auto& [start, unused] : parent_of) {
    std::string link = start;
    for (size_t steps = 0; parent_of.contains(link); ++steps) {
      if (steps > parent_of.size()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "URDF rejected: the joints form a cycle through link '", start, "' (no root link)"));
      }
      link = parent_of.at(link);
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<RobotModel> ParseUrdf(absl::string_view urdf_xml) {
  static std::mutex parse_mutex;
  if (absl::Status s = CheckUrdfLimits(urdf_xml); !s.ok()) return s;
  std::lock_guard<std::mutex> lock(parse_mutex);
  TiXmlDocument document;
  document.Parse(std::string(urdf_xml).c_str());
  if (absl::Status s = CheckWellFormedXml(document); !s.ok()) return s;
  if (absl::Status s = CheckJointsFormATree(document); !s.ok()) return s;
  urdf::ModelInterfaceSharedPtr urdf;
  CapturedUrdfdomErrors errors;
  try {
    urdf = urdf::parseURDF(std::string(urdf_xml));
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("URDF rejected: ", e.what()));
  }
  if (!urdf) return absl::InvalidArgumentError(absl::StrCat("URDF rejected: ", errors.Joined()));
  absl::StatusOr<RobotModel> model = FromUrdfdom(*urdf);
  if (!model.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("URDF rejected: ", model.status().message()));
  }
  return model;
}

absl::StatusOr<RobotModel> LoadUrdfFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read URDF file '", path, "'"));
  std::ostringstream text;
  text << file.rdbuf();
  absl::StatusOr<RobotModel> model = ParseUrdf(text.str());
  if (!model.ok()) {
    return absl::Status(model.status().code(), absl::StrCat(path, ": ", model.status().message()));
  }
  return model;
}

}  // namespace designate::robot_model
