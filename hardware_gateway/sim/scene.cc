#include "hardware_gateway/sim/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "hardware_gateway/assets.h"

namespace designate::hardware {
namespace {

const std::vector<std::string> kSceneNames = {"objects_on_ground", "bag_on_table",
                                              "calibration_board"};

absl::Status Fail(const std::string& where, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(where, ": ", what));
}

absl::Status CheckKeys(const YAML::Node& node, const std::string& where,
                       const std::set<std::string>& allowed) {
  if (!node.IsMap()) return Fail(where, "must be a mapping");
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (!allowed.contains(key)) {
      return Fail(where, absl::StrCat("unknown key '", key,
                                      "' (expected: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<double> Number(const YAML::Node& node, const std::string& where) {
  const double value = node.as<double>();
  if (!std::isfinite(value)) return Fail(where, "is not finite");
  return value;
}

absl::StatusOr<double> Positive(const YAML::Node& parent, const char* key,
                                const std::string& where) {
  if (!parent[key]) return Fail(where, absl::StrCat("needs '", key, "'"));
  absl::StatusOr<double> value = Number(parent[key], absl::StrCat(where, ".", key));
  if (!value.ok()) return value;
  if (*value <= 0)
    return Fail(absl::StrCat(where, ".", key), absl::StrCat("must be > 0, got ", *value));
  return value;
}

absl::StatusOr<Eigen::Vector3d> Triple(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != 3) return Fail(where, "must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    absl::StatusOr<double> x = Number(node[i], where);
    if (!x.ok()) return x.status();
    v[i] = *x;
  }
  return v;
}

absl::StatusOr<Rgb> Color(const YAML::Node& node, const std::string& where) {
  absl::StatusOr<Eigen::Vector3d> v = Triple(node, where);
  if (!v.ok()) return v.status();
  if (v->minCoeff() < 0 || v->maxCoeff() > 255) return Fail(where, "components must be in 0..255");
  return Rgb{static_cast<float>(v->x()), static_cast<float>(v->y()), static_cast<float>(v->z())};
}

absl::Status ReadPose(const YAML::Node& node, const std::string& where, Eigen::Isometry3d* X_WS) {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (node["position"]) {
    absl::StatusOr<Eigen::Vector3d> p = Triple(node["position"], where + ".position");
    if (!p.ok()) return p.status();
    position = *p;
  }
  if (node["rpy"]) {
    absl::StatusOr<Eigen::Vector3d> r = Triple(node["rpy"], where + ".rpy");
    if (!r.ok()) return r.status();
    rpy = *r;
  }
  *X_WS = Eigen::Translation3d(position) * Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  return absl::OkStatus();
}

absl::Status ReadDimensions(const YAML::Node& node, const std::string& where,
                            const std::string& kind, Shape* shape) {
  if (kind == "box") {
    shape->kind = Shape::Kind::kBox;
    if (!node["size"]) return Fail(where, "a box needs 'size'");
    absl::StatusOr<Eigen::Vector3d> size = Triple(node["size"], where + ".size");
    if (!size.ok()) return size.status();
    if (size->minCoeff() <= 0) return Fail(where + ".size", "edges must be > 0");
    shape->size = *size;
    return absl::OkStatus();
  }
  if (kind == "checkerboard") {
    shape->kind = Shape::Kind::kCheckerboard;
    absl::StatusOr<double> square = Positive(node, "square_m", where);
    if (!square.ok()) return square.status();
    shape->square_m = *square;
    if (!node["rows"] || !node["cols"])
      return Fail(where, "a checkerboard needs 'rows' and 'cols'");
    shape->rows = node["rows"].as<int>();
    shape->cols = node["cols"].as<int>();
    if (shape->rows < 2 || shape->cols < 2) return Fail(where, "rows and cols must be >= 2");
    SizeCheckerboard(shape);
    return absl::OkStatus();
  }
  absl::StatusOr<double> radius = Positive(node, "radius", where);
  if (!radius.ok()) return radius.status();
  shape->radius = *radius;
  if (kind == "sphere") {
    shape->kind = Shape::Kind::kSphere;
    return absl::OkStatus();
  }
  if (kind != "cylinder" && kind != "capsule") {
    return Fail(where, absl::StrCat("unknown shape '", kind,
                                    "' (expected: box, sphere, cylinder, capsule, checkerboard)"));
  }
  shape->kind = kind == "cylinder" ? Shape::Kind::kCylinder : Shape::Kind::kCapsule;
  absl::StatusOr<double> length = Positive(node, "length", where);
  if (!length.ok()) return length.status();
  shape->length = *length;
  return absl::OkStatus();
}

absl::StatusOr<Shape> ReadObject(const YAML::Node& node, int index) {
  std::string where = absl::StrCat("objects[", index, "]");
  if (absl::Status s = CheckKeys(node, where,
                                 {"name", "shape", "size", "radius", "length", "rows", "cols",
                                  "square_m", "position", "rpy", "color"});
      !s.ok()) {
    return s;
  }
  Shape shape;
  shape.name = node["name"] ? node["name"].as<std::string>() : absl::StrCat("object_", index);
  where = absl::StrCat(where, " '", shape.name, "'");
  if (!node["shape"]) return Fail(where, "needs 'shape'");
  if (absl::Status s = ReadDimensions(node, where, node["shape"].as<std::string>(), &shape);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ReadPose(node, where, &shape.X_WS); !s.ok()) return s;
  if (node["color"]) {
    absl::StatusOr<Rgb> color = Color(node["color"], where + ".color");
    if (!color.ok()) return color.status();
    shape.color = *color;
  }
  return shape;
}

absl::Status ReadGround(const YAML::Node& node, Ground* ground) {
  if (absl::Status s = CheckKeys(node, "ground", {"present", "height", "color", "checker_m"});
      !s.ok()) {
    return s;
  }
  if (node["present"]) ground->present = node["present"].as<bool>();
  if (node["height"]) {
    absl::StatusOr<double> h = Number(node["height"], "ground.height");
    if (!h.ok()) return h.status();
    ground->height = *h;
  }
  if (node["color"]) {
    absl::StatusOr<Rgb> color = Color(node["color"], "ground.color");
    if (!color.ok()) return color.status();
    ground->color = *color;
  }
  if (node["checker_m"]) {
    absl::StatusOr<double> c = Number(node["checker_m"], "ground.checker_m");
    if (!c.ok()) return c.status();
    if (*c < 0) return Fail("ground.checker_m", "must be >= 0");
    ground->checker_m = *c;
  }
  return absl::OkStatus();
}

absl::Status ReadLight(const YAML::Node& node, Scene* scene) {
  if (absl::Status s = CheckKeys(node, "light", {"direction", "ambient"}); !s.ok()) return s;
  if (node["direction"]) {
    absl::StatusOr<Eigen::Vector3d> d = Triple(node["direction"], "light.direction");
    if (!d.ok()) return d.status();
    if (d->norm() < 1e-9) return Fail("light.direction", "must not be zero");
    scene->light_direction_W = d->normalized();
  }
  if (node["ambient"]) {
    absl::StatusOr<double> a = Number(node["ambient"], "light.ambient");
    if (!a.ok()) return a.status();
    if (*a < 0 || *a > 1) return Fail("light.ambient", "must be in 0..1");
    scene->ambient = *a;
  }
  return absl::OkStatus();
}

absl::StatusOr<Scene> ReadScene(const YAML::Node& doc) {
  if (absl::Status s = CheckKeys(doc, "the scene", {"name", "ground", "light", "objects"});
      !s.ok()) {
    return s;
  }
  Scene scene;
  if (doc["name"]) scene.name = doc["name"].as<std::string>();
  if (doc["ground"]) {
    if (absl::Status s = ReadGround(doc["ground"], &scene.ground); !s.ok()) return s;
  }
  if (doc["light"]) {
    if (absl::Status s = ReadLight(doc["light"], &scene); !s.ok()) return s;
  }
  if (const YAML::Node objects = doc["objects"]) {
    if (!objects.IsSequence()) return Fail("objects", "must be a list");
    std::set<std::string> names;
    for (size_t i = 0; i < objects.size(); ++i) {
      absl::StatusOr<Shape> shape = ReadObject(objects[i], static_cast<int>(i));
      if (!shape.ok()) return shape.status();
      if (!names.insert(shape->name).second) {
        return Fail(absl::StrCat("objects[", i, "]"),
                    absl::StrCat("name '", shape->name, "' repeats"));
      }
      scene.objects.push_back(*std::move(shape));
    }
  }
  return scene;
}

}  // namespace

const Shape* Scene::Find(absl::string_view name) const {
  for (const Shape& shape : objects) {
    if (shape.name == name) return &shape;
  }
  return nullptr;
}

absl::StatusOr<Scene> ParseScene(absl::string_view yaml_text, absl::string_view source) {
  try {
    YAML::Node doc = YAML::Load(std::string(yaml_text));
    if (doc.IsNull()) doc = YAML::Node(YAML::NodeType::Map);
    absl::StatusOr<Scene> scene = ReadScene(doc);
    if (!scene.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": ", scene.status().message()));
    }
    return scene;
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", e.what()));
  }
}

absl::StatusOr<Scene> LoadScene(const std::string& path_or_name) {
  for (const std::string& name : kSceneNames) {
    if (path_or_name == name) {
      return ParseScene(EmbeddedAsset(absl::StrCat("scenes/", name, ".yaml")), name);
    }
  }
  std::ifstream file(path_or_name);
  if (!file) {
    return absl::NotFoundError(
        absl::StrCat("scene file '", path_or_name,
                     "' cannot be read (built-in scenes: ", absl::StrJoin(kSceneNames, ", "), ")"));
  }
  std::ostringstream text;
  text << file.rdbuf();
  return ParseScene(text.str(), path_or_name);
}

std::vector<std::string> BuiltInSceneNames() { return kSceneNames; }

}  // namespace designate::hardware
