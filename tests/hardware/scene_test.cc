#include "hardware_gateway/sim/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace designate::hardware {
namespace {

using ::testing::HasSubstr;

TEST(SceneTest, BuiltInScenesLoad) {
  for (const std::string& name : BuiltInSceneNames()) {
    absl::StatusOr<Scene> scene = LoadScene(name);
    ASSERT_TRUE(scene.ok()) << scene.status();
    EXPECT_EQ(scene->name, name);
    EXPECT_FALSE(scene->objects.empty());
  }
  EXPECT_NE(LoadScene("objects_on_ground")->Find("red_box"), nullptr);
  EXPECT_NE(LoadScene("bag_on_table")->Find("bag"), nullptr);
}

TEST(SceneTest, ParsesShapesPosesAndColours) {
  absl::StatusOr<Scene> scene = ParseScene(R"(
ground: {height: 0.1, checker_m: 0}
objects:
  - {name: b, shape: box, size: [1, 2, 3], position: [1, 2, 3], rpy: [0, 0, 1.5707963267948966], color: [1, 2, 3]}
  - {name: c, shape: capsule, radius: 0.1, length: 0.5}
)",
                                           "test");
  ASSERT_TRUE(scene.ok()) << scene.status();
  EXPECT_DOUBLE_EQ(scene->ground.height, 0.1);
  const Shape& b = scene->objects[0];
  EXPECT_EQ(b.kind, Shape::Kind::kBox);
  EXPECT_TRUE(b.X_WS.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(
      (b.X_WS.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(b.color.g, 2);
  EXPECT_EQ(scene->objects[1].kind, Shape::Kind::kCapsule);
}

struct BadScene {
  const char* yaml;
  const char* message;
};

TEST(SceneTest, BadScenesAreRefusedNamingTheProblem) {
  const BadScene cases[] = {
      {"objects: [{name: a, shape: cone, radius: 1}]", "unknown shape 'cone'"},
      {"objects: [{name: a, shape: sphere, radius: -1}]", "objects[0] 'a'.radius: must be > 0"},
      {"objects: [{name: a, shape: sphere}]", "needs 'radius'"},
      {"objects: [{name: a, shape: box, size: [1, 2]}]", "size: must be a list of 3 numbers"},
      {"objects: [{name: a, shape: sphere, radius: 1, colour: [1, 2, 3]}]", "unknown key 'colour'"},
      {"objects: [{name: a, shape: sphere, radius: 1, color: [1, 2, 300]}]", "0..255"},
      {"objects: [{name: a, shape: sphere, radius: 1}, {name: a, shape: sphere, radius: 1}]",
       "'a' repeats"},
      {"objects: [{name: a, shape: sphere, radius: .nan}]", "not finite"},
      {"lights: {}", "unknown key 'lights'"},
      {"objects: [{name: a", "file.yaml"},
  };
  for (const BadScene& c : cases) {
    absl::StatusOr<Scene> scene = ParseScene(c.yaml, "file.yaml");
    ASSERT_FALSE(scene.ok()) << c.yaml;
    EXPECT_EQ(scene.status().code(), absl::StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_THAT(std::string(scene.status().message()), HasSubstr(c.message)) << c.yaml;
    EXPECT_THAT(std::string(scene.status().message()), HasSubstr("file.yaml")) << c.yaml;
  }
}

TEST(SceneTest, AMissingFileIsNotFound) {
  EXPECT_EQ(LoadScene("/nonexistent/scene.yaml").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace designate::hardware
