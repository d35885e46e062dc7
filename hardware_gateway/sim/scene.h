#pragma once

// A simulated scene: a ground plane, a light and solid primitives, read from YAML
// (docs/hardware_gateway.md "Scene files"). Poses are in the rig's root frame W (the URDF's root
// link), metres and radians (roll, pitch, yaw about fixed x, y, z). Colours are RGB 0..255.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "hardware_gateway/sim/shapes.h"

namespace designate::hardware {

struct Scene {
  std::string name;
  Ground ground;
  Eigen::Vector3d light_direction_W = Eigen::Vector3d(0.3, 0.2, -1.0).normalized();  // unit.
  double ambient = 0.4;  // 0..1 share of light that reaches surfaces facing away.
  std::vector<Shape> objects;

  /// The object called `name`, or nullptr.
  const Shape* Find(absl::string_view name) const;
};

/// Parses scene YAML. INVALID_ARGUMENT starting with `source` (the file's name) and naming the
/// object and key for any problem: unknown keys or shapes, missing or non-positive sizes,
/// values that are not finite, colours outside 0..255, duplicate names.
absl::StatusOr<Scene> ParseScene(absl::string_view yaml_text, absl::string_view source);

/// A scene by file path, or one of the built-in scenes by name ("objects_on_ground",
/// "bag_on_table", "calibration_board"). A missing file: NOT_FOUND naming it.
absl::StatusOr<Scene> LoadScene(const std::string& path_or_name);

/// Names of the built-in scenes; the first is the default.
std::vector<std::string> BuiltInSceneNames();

}  // namespace designate::hardware
