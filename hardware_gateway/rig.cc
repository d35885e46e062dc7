#include "hardware_gateway/rig.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "hardware_gateway/assets.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/sim_world.h"
#include "libs/config/config_node.h"
#include "libs/geometry/rigid_transform.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/urdf_parser.h"

namespace designate::hardware {
namespace {

using robot_model::RobotModel;

const std::vector<std::string> kDeviceKeys = {"pan_tilt", "range_sensor", "arm", "cameras", "base"};
const std::vector<std::string> kTopKeys = {"time_scale", "seed",         "scene",    "variant",
                                           "robot",      "end_effector", "pan_tilt", "range_sensor",
                                           "arm",        "cameras",      "base"};
const std::vector<std::string> kVariants = {"lidar_ptu", "rgbd_mast", "rgbd_ptu", "lidar3d_mast"};

/// Whether the user's `key` section is laid over the built-in one key by key (so that the
/// built-in defaults hold for what it leaves out) rather than replacing it: when both are
/// mappings describing the same thing: the robot and its end effector while the built-in robot
/// is used (no urdf_file of the user's), a device section whose driver is the built-in one's.
bool LaidOver(const std::string& key, const YAML::Node& builtin, const YAML::Node& user,
              bool own_robot) {
  if (!builtin || !builtin.IsMap() || !user.IsMap() || own_robot) return false;
  if (key == "robot" || key == "end_effector") return true;
  if (std::find(kDeviceKeys.begin(), kDeviceKeys.end(), key) == kDeviceKeys.end()) return false;
  const YAML::Node driver = user["driver"];
  return !driver || (driver.IsScalar() && builtin["driver"] && builtin["driver"].IsScalar() &&
                     driver.Scalar() == builtin["driver"].Scalar());
}

/// The built-in rig, then the chosen variant's keys, then the user's laid over it (see BuildRig).
absl::StatusOr<YAML::Node> MergedSection(const YAML::Node& section) {
  YAML::Node merged = YAML::Load(std::string(EmbeddedAsset("rigs/eod_rig.yaml")));
  if (!section || section.IsNull()) return merged;
  const config::ConfigNode user(section, "hardware_gateway");
  if (absl::Status s = user.CheckKeys(kTopKeys); !s.ok()) return s;
  absl::StatusOr<std::string> variant = user.String("variant", "lidar_ptu");
  if (!variant.ok()) return variant.status();
  if (std::find(kVariants.begin(), kVariants.end(), *variant) == kVariants.end()) {
    return user.Error("variant", absl::StrCat("unknown built-in rig variant '", *variant,
                                              "' (known: ", absl::StrJoin(kVariants, ", "), ")"));
  }
  if (*variant != "lidar_ptu") {
    const YAML::Node overlay =
        YAML::Load(std::string(EmbeddedAsset(absl::StrCat("rigs/variants/", *variant, ".yaml"))));
    for (const auto& entry : overlay) merged[entry.first.as<std::string>()] = entry.second;
  }
  const bool own_robot = user.Has("robot") && user.Child("robot").Has("urdf_file") &&
                         !section["robot"]["urdf_file"].as<std::string>().empty();
  if (own_robot) {
    for (const std::string& key : kDeviceKeys) merged.remove(key);
  }
  for (const auto& entry : section) {
    const std::string key = entry.first.as<std::string>();
    if (key == "variant") continue;
    YAML::Node builtin = merged[key];
    if (LaidOver(key, builtin, entry.second, own_robot)) {
      for (const auto& field : entry.second) builtin[field.first.as<std::string>()] = field.second;
    } else {
      merged[key] = entry.second;
    }
  }
  return merged;
}

absl::StatusOr<std::string> ReadText(const std::string& path, const std::string& key) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat(key, ": file '", path, "' cannot be read"));
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

absl::Status ReadStaticTransforms(const config::ConfigNode& robot, RigDescription* description) {
  if (!robot.Has("static_transforms")) return absl::OkStatus();
  const YAML::Node list = robot.node()["static_transforms"];
  if (!list.IsSequence()) return robot.Error("static_transforms", "must be a list");
  for (size_t i = 0; i < list.size(); ++i) {
    const config::ConfigNode entry(list[i],
                                   absl::StrCat(robot.path(), ".static_transforms[", i, "]"));
    if (absl::Status s = entry.CheckKeys({"parent", "child", "xyz", "rpy"}); !s.ok()) return s;
    absl::StatusOr<std::string> parent = entry.String("parent", "");
    absl::StatusOr<std::string> child = entry.String("child", "");
    if (!parent.ok()) return parent.status();
    if (!child.ok()) return child.status();
    if (parent->empty() || child->empty()) return entry.Error("", "needs 'parent' and 'child'");
    for (const auto& [key, name] : {std::pair{"parent", *parent}, std::pair{"child", *child}}) {
      // The names go into the URDF's XML: nothing that could end an attribute or a tag.
      if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                 "0123456789_-./") != std::string::npos) {
        return entry.Error(key,
                           absl::StrCat("'", name, "' may hold only letters, digits and _ - . /"));
      }
    }
    absl::StatusOr<Eigen::Vector3d> xyz = entry.Vector3("xyz", Eigen::Vector3d::Zero());
    absl::StatusOr<Eigen::Vector3d> rpy = entry.Vector3("rpy", Eigen::Vector3d::Zero());
    if (!xyz.ok()) return xyz.status();
    if (!rpy.ok()) return rpy.status();
    // docs/limits.md: lengths and angles within +-1e4 (m or rad), as the URDF's own.
    for (const auto& [key, value] : {std::pair{"xyz", *xyz}, std::pair{"rpy", *rpy}}) {
      if (value.cwiseAbs().maxCoeff() > 1e4) {
        return entry.Error(key, absl::StrCat("(", value.x(), ", ", value.y(), ", ", value.z(),
                                             ") is beyond +-1e4"));
      }
    }
    description->static_transforms.push_back(
        {*parent, *child, geometry::MakeTransform(*xyz, *rpy), *xyz, *rpy});
  }
  return absl::OkStatus();
}

/// What AddStaticLinks added to the robot's file, so the base can be placed without parsing the
/// text again.
struct AddedFrames {
  std::string root;  // the URDF's root after the additions.
  std::set<std::string> links, joints;
};

/// Each static transform's child becomes a fixed link of the URDF (a camera or sensor frame an
/// integrator adds without editing the robot's file), so every service sees the same frames. One
/// transform may instead give the URDF's root a new parent (the robot placed in a world frame,
/// which the scene and the ground are then given in).
absl::Status AddStaticLinks(const config::ConfigNode& robot, const RobotModel& stock,
                            RigDescription* description, AddedFrames* frames) {
  const std::string root = stock.link(stock.root_link()).name;
  frames->root = root;
  if (description->static_transforms.empty()) return absl::OkStatus();
  std::string links;
  std::set<std::string>& added = frames->links;
  bool rerooted = false;
  const auto known = [&](const std::string& link) {
    return stock.HasLink(link) || added.contains(link);
  };
  for (size_t i = 0; i < description->static_transforms.size(); ++i) {
    const StaticTransform& t = description->static_transforms[i];
    const std::string key = absl::StrCat("static_transforms[", i, "]");
    if (t.child == root && !rerooted && !known(t.parent)) {
      rerooted = true;  // a new root above the robot's.
      frames->root = t.parent;
      added.insert(t.parent);
      absl::StrAppendFormat(&links, "  <link name=\"%s\"/>\n", t.parent);
    } else {
      if (!known(t.parent))
        return robot.Error(key + ".parent", absl::StrCat("'", t.parent, "' is not a link"));
      if (known(t.child))
        return robot.Error(key + ".child",
                           absl::StrCat("'", t.child, "' is already a link (only the root '", root,
                                        "' may be given a parent, once)"));
      added.insert(t.child);
      absl::StrAppendFormat(&links, "  <link name=\"%s\"/>\n", t.child);
    }
    absl::StrAppendFormat(&links,
                          "  <joint name=\"%s_static\" type=\"fixed\"><parent link=\"%s\"/>"
                          "<child link=\"%s\"/><origin xyz=\"%.9g %.9g %.9g\" "
                          "rpy=\"%.9g %.9g %.9g\"/></joint>\n",
                          t.child, t.parent, t.child, t.xyz.x(), t.xyz.y(), t.xyz.z(), t.rpy.x(),
                          t.rpy.y(), t.rpy.z());
    frames->joints.insert(t.child + "_static");
  }
  const size_t end = description->urdf.rfind("</robot>");
  if (end == std::string::npos) return robot.Error("urdf_file", "has no </robot> end tag");
  description->urdf.insert(end, links);
  return absl::OkStatus();
}

/// A `base` section puts the robot on a planar base: an odometry frame becomes the URDF's root,
/// with the joints base_x, base_y (prismatic) and base_yaw (continuous) down to the robot's own
/// root link, which the base drives. The scene and the ground are then given in the odometry
/// frame, which coincides with the robot's root at start.
absl::Status AddBaseJoints(const config::ConfigNode& base, const RobotModel& stock,
                           const AddedFrames& added, RigDescription* description) {
  absl::StatusOr<std::string> odom = base.String("odom_frame", "odom");
  if (!odom.ok()) return odom.status();
  const std::string& root = added.root;
  const std::vector<std::string> joints = {"base_x", "base_y", "base_yaw"};
  const std::vector<std::string> links = {*odom, "base_x_link", "base_y_link"};
  for (const std::string& name : links) {
    if (stock.HasLink(name) || added.links.contains(name))
      return base.Error("odom_frame", absl::StrCat("'", name, "' is already a link of the URDF"));
  }
  for (const std::string& name : joints) {
    if (stock.FindJoint(name).ok() || added.joints.contains(name))
      return base.Error("", absl::StrCat("the URDF already has a joint '", name,
                                         "' (the base's planar joints are base_x, base_y, "
                                         "base_yaw)"));
  }
  if (odom->find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                              "0123456789_-./") != std::string::npos) {
    return base.Error("odom_frame",
                      absl::StrCat("'", *odom, "' may hold only letters, digits and _ - . /"));
  }
  constexpr double kTravelM = 1000;  // how far odometry may run from where it started.
  std::string xml;
  for (const std::string& name : links)
    absl::StrAppendFormat(&xml, "  <link name=\"%s\"/>\n", name);
  const char* axes[] = {"1 0 0", "0 1 0", "0 0 1"};
  const std::string children[] = {links[1], links[2], root};
  for (int i = 0; i < 3; ++i) {
    absl::StrAppendFormat(
        &xml,
        "  <joint name=\"%s\" type=\"%s\"><parent link=\"%s\"/><child link=\"%s\"/>"
        "<axis xyz=\"%s\"/><limit %s velocity=\"100\" effort=\"0\"/></joint>\n",
        joints[i], i < 2 ? "prismatic" : "continuous", links[i], children[i], axes[i],
        i < 2 ? absl::StrFormat("lower=\"%g\" upper=\"%g\"", -kTravelM, kTravelM) : "");
  }
  const size_t end = description->urdf.rfind("</robot>");
  if (end == std::string::npos) return base.Error("", "the URDF has no </robot> end tag");
  description->urdf.insert(end, xml);
  description->base = {*odom, root, joints};
  return absl::OkStatus();
}

absl::StatusOr<Eigen::VectorXd> ReadInitialState(const config::ConfigNode& robot,
                                                 const RobotModel& model) {
  Eigen::VectorXd q = model.DefaultPositions();
  if (!robot.Has("initial_joint_state")) return q;
  const YAML::Node map = robot.node()["initial_joint_state"];
  if (!map.IsMap()) return robot.Error("initial_joint_state", "must map joint names to positions");
  std::vector<std::string> names;
  std::vector<double> values;
  const config::ConfigNode state(map, robot.path() + ".initial_joint_state");
  for (const auto& entry : map) {
    const std::string name = entry.first.as<std::string>();
    absl::StatusOr<double> value = state.Double(name, 0.0);
    if (!value.ok()) return value.status();
    names.push_back(name);
    values.push_back(*value);
  }
  if (absl::Status s = model.SetNamedPositions(names, values, &q); !s.ok()) {
    return robot.Error("initial_joint_state", std::string(s.message()));
  }
  for (int i = 0; i < model.num_positions(); ++i) {
    const auto& limits = model.joint(model.position_joint_indices()[i]).limits;
    if (q[i] < limits.lower - 1e-9 || q[i] > limits.upper + 1e-9) {
      return robot.Error(
          "initial_joint_state",
          absl::StrCat("joint '", model.joint(model.position_joint_indices()[i]).name, "' at ",
                       q[i], " is outside its limits [", limits.lower, ", ", limits.upper, "]"));
    }
  }
  return q;
}

absl::Status ReadEndEffector(const config::ConfigNode& node, RigDescription* description) {
  EndEffector& ee = description->end_effector;
  ee.tip_link = description->arm_tip_link;
  if (!node.node() || node.node().IsNull()) return absl::OkStatus();
  if (absl::Status s =
          node.CheckKeys({"pitch_method", "pitch_value", "tip_link", "tool_xyz", "tool_rpy"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<int> method = node.Int("pitch_method", 2);
  if (!method.ok()) return method.status();
  if (*method != 1 && *method != 2)
    return node.Error("pitch_method", absl::StrCat("must be 1 or 2, got ", *method));
  ee.pitch_method = *method;
  absl::StatusOr<double> value = node.Double("pitch_value", 0.0);
  if (!value.ok()) return value.status();
  ee.pitch_value = *value;
  absl::StatusOr<std::string> tip = node.String("tip_link", description->arm_tip_link);
  if (!tip.ok()) return tip.status();
  ee.tip_link = *tip;
  absl::StatusOr<Eigen::Isometry3d> X_TE = node.Pose("tool_xyz", "tool_rpy");
  if (!X_TE.ok()) return X_TE.status();
  ee.X_TE = *X_TE;
  return absl::OkStatus();
}

absl::Status ReadRobot(const config::ConfigNode& robot, const config::ConfigNode& base_node,
                       RigContext* context, RigDescription* description,
                       std::unique_ptr<RobotModel>* model) {
  if (absl::Status s = robot.CheckKeys({"urdf_file", "arm_base_link", "arm_tip_link", "ground",
                                        "initial_joint_state", "static_transforms"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> urdf_file = robot.String("urdf_file", "");
  if (!urdf_file.ok()) return urdf_file.status();
  if (urdf_file->empty()) {
    description->urdf = std::string(EmbeddedAsset("rigs/eod_rig.urdf"));
  } else {
    absl::StatusOr<std::string> text =
        ReadText(context->Resolve(*urdf_file), robot.path() + ".urdf_file");
    if (!text.ok()) return text.status();
    description->urdf = *std::move(text);
  }
  if (absl::Status s = ReadStaticTransforms(robot, description); !s.ok()) return s;
  // The robot's own file is parsed once; only when links or the base's joints were added to it is
  // the text parsed again, so the model is always the parse of the URDF the gateway serves.
  const auto parse = [&]() -> absl::StatusOr<RobotModel> {
    absl::StatusOr<RobotModel> parsed = robot_model::ParseUrdf(description->urdf);
    if (parsed.ok()) return parsed;
    return absl::Status(
        parsed.status().code(),
        absl::StrCat(robot.path(), ".urdf_file '", urdf_file->empty() ? "(built-in)" : *urdf_file,
                     "': ", parsed.status().message()));
  };
  absl::StatusOr<RobotModel> parsed = parse();
  if (!parsed.ok()) return parsed.status();
  const bool has_base = base_node.node() && !base_node.node().IsNull();
  if (!description->static_transforms.empty() || has_base) {
    AddedFrames added;
    if (absl::Status s = AddStaticLinks(robot, *parsed, description, &added); !s.ok()) return s;
    if (has_base) {
      if (absl::Status s = AddBaseJoints(base_node, *parsed, added, description); !s.ok()) return s;
    }
    parsed = parse();
    if (!parsed.ok()) return parsed.status();
  }
  *model = std::make_unique<RobotModel>(*std::move(parsed));
  absl::StatusOr<std::string> base = robot.String("arm_base_link", "");
  absl::StatusOr<std::string> tip = robot.String("arm_tip_link", "");
  if (!base.ok()) return base.status();
  if (!tip.ok()) return tip.status();
  if (tip->empty()) return robot.Error("arm_tip_link", "must name the arm's last link");
  description->arm_base_link = base->empty() ? (*model)->link((*model)->root_link()).name : *base;
  description->arm_tip_link = *tip;
  absl::StatusOr<robot_model::KinematicChain> chain =
      robot_model::GetChain(**model, description->arm_base_link, description->arm_tip_link);
  if (!chain.ok()) return robot.Error("arm_tip_link", std::string(chain.status().message()));
  for (int joint : chain->movable_joints)
    description->arm_joint_names.push_back((*model)->joint(joint).name);
  const config::ConfigNode ground = robot.Child("ground");
  if (robot.Has("ground")) {
    if (absl::Status s = ground.CheckKeys({"point", "normal"}); !s.ok()) return s;
    absl::StatusOr<Eigen::Vector3d> point = ground.Vector3("point", Eigen::Vector3d::Zero());
    absl::StatusOr<Eigen::Vector3d> normal = ground.Vector3("normal", Eigen::Vector3d::UnitZ());
    if (!point.ok()) return point.status();
    if (!normal.ok()) return normal.status();
    if (normal->norm() < 1e-9) return ground.Error("normal", "must not be zero");
    description->p_WGround_W = *point;
    description->n_Ground_W = normal->normalized();
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> DriverOf(const config::ConfigNode& node) {
  absl::StatusOr<std::string> driver = node.String("driver", "sim");
  if (!driver.ok()) return driver.status();
  if (driver->empty()) return node.Error("driver", "must not be empty");
  return driver;
}

template <typename Device>
absl::StatusOr<std::unique_ptr<Device>> MakeDevice(const std::string& kind,
                                                   const config::ConfigNode& node,
                                                   RigContext& context,
                                                   std::vector<DeviceEntry>* devices,
                                                   std::string frame_id = "") {
  absl::StatusOr<std::string> driver = DriverOf(node);
  if (!driver.ok()) return driver.status();
  absl::StatusOr<std::unique_ptr<Device>> device =
      DriverRegistry<Device>::Get().Create(kind, *driver, node, context);
  if (!device.ok()) return device.status();
  for (const DeviceEntry& entry : *devices) {
    if (entry.id == (*device)->id())
      return node.Error("id", absl::StrCat("device id '", entry.id, "' repeats"));
  }
  devices->push_back({(*device)->id(), kind, *driver, frame_id});
  return device;
}

}  // namespace

absl::StatusOr<SimWorld*> RigContext::World() {
  if (!world) {
    absl::StatusOr<Scene> loaded =
        LoadScene(scene.empty() ? BuiltInSceneNames().front() : Resolve(scene));
    if (!loaded.ok()) return loaded.status();
    world = std::make_shared<SimWorld>(*std::move(loaded), model, joints);
  }
  return world.get();
}

std::string RigContext::Resolve(const std::string& path) const {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  for (const std::string& name : BuiltInSceneNames()) {
    if (path == name) return path;
  }
  return (std::filesystem::path(base_dir) / path).string();
}

int64_t RigContext::PlaybackStartNs() {
  if (playback_start_ns == 0) playback_start_ns = clock->NowNs();
  return playback_start_ns;
}

Rig::~Rig() = default;

absl::StatusOr<Camera*> Rig::FindCamera(const std::string& id) const {
  if (cameras_.empty()) return absl::NotFoundError("this rig has no camera");
  if (id.empty()) return cameras_.front().get();
  std::vector<std::string> ids;
  for (const auto& camera : cameras_) {
    if (camera->id() == id) return camera.get();
    ids.push_back(camera->id());
  }
  return absl::NotFoundError(
      absl::StrCat("unknown camera '", id, "' (cameras: ", absl::StrJoin(ids, ", "), ")"));
}

absl::StatusOr<RangeSensor*> Rig::FindRangeSensor(const std::string& id) const {
  if (range_sensors_.empty()) return absl::NotFoundError("this rig has no 3D sensor");
  if (id.empty()) return range_sensors_.front().get();
  std::vector<std::string> ids;
  for (const auto& sensor : range_sensors_) {
    if (sensor->id() == id) return sensor.get();
    ids.push_back(sensor->id());
  }
  return absl::NotFoundError(absl::StrCat("sensor_id '", id, "' is not a 3D sensor of this rig (",
                                          absl::StrJoin(ids, ", "), ")"));
}

DeviceHealth Rig::HealthOf(const DeviceEntry& entry) const {
  if (entry.kind == "pan_tilt" && pan_tilt_) return pan_tilt_->Health();
  if (entry.kind == "arm" && arm_) return arm_->Health();
  if (entry.kind == "base" && base_) return base_->Health();
  if (entry.kind == "range_sensor") {
    if (absl::StatusOr<RangeSensor*> s = FindRangeSensor(entry.id); s.ok()) return (*s)->Health();
  }
  if (entry.kind == "camera") {
    if (absl::StatusOr<Camera*> c = FindCamera(entry.id); c.ok()) return (*c)->Health();
  }
  return {.state = DeviceHealth::State::kDown, .detail = "not built"};
}

RangeSensor* Rig::PointedSensor() const {
  for (const auto& sensor : range_sensors_) {
    if (sensor->kind() == geometry::SensorKind::kSwept2d ||
        sensor->kind() == geometry::SensorKind::kPointed3d)
      return sensor.get();
  }
  return nullptr;
}

absl::StatusOr<std::unique_ptr<Rig>> BuildRig(const YAML::Node& section,
                                              const std::string& base_dir) {
  try {
    absl::StatusOr<YAML::Node> merged = MergedSection(section);
    if (!merged.ok()) return merged.status();
    const config::ConfigNode top(*merged, "hardware_gateway");
    std::unique_ptr<Rig> rig(new Rig());
    RigContext& context = rig->context_;
    context.base_dir = base_dir;
    absl::StatusOr<double> time_scale = top.InRange("time_scale", 1.0, 0.0, 1.0);
    absl::StatusOr<int> seed = top.Int("seed", 1);
    absl::StatusOr<std::string> scene = top.String("scene", "");
    if (!time_scale.ok()) return time_scale.status();
    if (!seed.ok()) return seed.status();
    if (!scene.ok()) return scene.status();
    rig->clock_ = std::make_unique<DeviceClock>(*time_scale);
    context.seed = static_cast<uint64_t>(*seed);
    context.scene = *scene;
    context.clock = rig->clock_.get();
    context.gate = &rig->gate_;
    context.description = &rig->description_;
    if (absl::Status s = ReadRobot(top.Child("robot"), top.Child("base"), &context,
                                   &rig->description_, &rig->model_);
        !s.ok()) {
      return s;
    }
    context.model = rig->model_.get();
    if (absl::Status s = ReadEndEffector(top.Child("end_effector"), &rig->description_); !s.ok())
      return s;
    absl::StatusOr<Eigen::VectorXd> q0 = ReadInitialState(top.Child("robot"), *rig->model_);
    if (!q0.ok()) return q0.status();
    rig->joints_ =
        std::make_unique<JointStateStore>(rig->model_->PositionNames(), *q0, rig->clock_.get());
    context.joints = rig->joints_.get();

    if (top.Has("pan_tilt")) {
      auto ptu = MakeDevice<PanTilt>("pan_tilt", top.Child("pan_tilt"), context, &rig->devices_);
      if (!ptu.ok()) return ptu.status();
      rig->pan_tilt_ = *std::move(ptu);
      context.pan_tilt = rig->pan_tilt_.get();
      rig->description_.ptu_joint_names = {rig->pan_tilt_->pan_joint(),
                                           rig->pan_tilt_->tilt_joint()};
      for (const std::string& joint : rig->description_.arm_joint_names) {
        if (joint == rig->pan_tilt_->pan_joint() || joint == rig->pan_tilt_->tilt_joint()) {
          return top.Child("robot").Error(
              "arm_tip_link", absl::StrCat("the arm chain from '", rig->description_.arm_base_link,
                                           "' to '", rig->description_.arm_tip_link,
                                           "' runs through the pan-tilt joint '", joint, "'"));
        }
      }
    }
    if (top.Has("arm")) {
      auto arm = MakeDevice<Manipulator>("arm", top.Child("arm"), context, &rig->devices_,
                                         rig->description_.arm_base_link);
      if (!arm.ok()) return arm.status();
      rig->arm_ = *std::move(arm);
    }
    if (top.Has("base") && !(*merged)["base"].IsNull()) {  // base: null, a robot without one.
      auto base = MakeDevice<MobileBase>("base", top.Child("base"), context, &rig->devices_,
                                         rig->description_.base.base_link);
      if (!base.ok()) return base.status();
      rig->base_ = *std::move(base);
    }
    if (top.Has("range_sensor")) {  // one sensor (a mapping) or several (a list).
      const YAML::Node sensors = (*merged)["range_sensor"];
      const size_t count = sensors.IsSequence() ? sensors.size() : 1;
      if (sensors.IsSequence() && count == 0) return top.Error("range_sensor", "lists no sensor");
      for (size_t i = 0; i < count; ++i) {
        const config::ConfigNode node =
            sensors.IsSequence()
                ? config::ConfigNode(sensors[i],
                                     absl::StrCat("hardware_gateway.range_sensor[", i, "]"))
                : top.Child("range_sensor");
        auto sensor = MakeDevice<RangeSensor>("range_sensor", node, context, &rig->devices_);
        if (!sensor.ok()) return sensor.status();
        rig->devices_.back().frame_id = (*sensor)->frame_id();
        rig->range_sensors_.push_back(*std::move(sensor));
      }
    }
    if (top.Has("cameras")) {
      const YAML::Node list = (*merged)["cameras"];
      if (!list.IsSequence()) return top.Error("cameras", "must be a list");
      for (size_t i = 0; i < list.size(); ++i) {
        const config::ConfigNode node(list[i], absl::StrCat("hardware_gateway.cameras[", i, "]"));
        auto camera = MakeDevice<Camera>("camera", node, context, &rig->devices_);
        if (!camera.ok()) return camera.status();
        rig->devices_.back().frame_id = (*camera)->frame_id();
        rig->cameras_.push_back(*std::move(camera));
      }
    }
    return rig;
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("hardware_gateway: ", e.what()));
  }
}

}  // namespace designate::hardware
