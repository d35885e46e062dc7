// Typed reads of a YAML mapping (libs/config/config_node.h): every value read as its type, the
// fallback when the key is absent, and every bad value INVALID_ARGUMENT naming the key by its
// full path, never yaml-cpp's own exception text.

#include "libs/config/config_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace designate::config {
namespace {

using ::testing::HasSubstr;

ConfigNode Node(const std::string& yaml) {
  return ConfigNode(YAML::Load(yaml), "hardware_gateway.cameras[0]");
}

TEST(ConfigNodeTest, ReadsEachTypeAndFallsBackWhenAbsent) {
  const ConfigNode n = Node(
      "{name: mast, fx: 525.5, count: 3, on: true, list: [1, 2.5], v: [0, 1, 2], "
      "xyz: [1, 2, 3], rpy: [0, 0, 1.5707963267948966]}");
  EXPECT_EQ(*n.String("name", "x"), "mast");
  EXPECT_EQ(*n.String("absent", "x"), "x");
  EXPECT_DOUBLE_EQ(*n.Double("fx", 0), 525.5);
  EXPECT_DOUBLE_EQ(*n.Double("absent", 7), 7);
  EXPECT_EQ(*n.Int("count", 0), 3);
  EXPECT_TRUE(*n.Bool("on", false));
  EXPECT_FALSE(*n.Bool("absent", false));
  EXPECT_EQ(*n.Doubles("list", {}), (std::vector<double>{1, 2.5}));
  EXPECT_TRUE(n.Vector3("v", Eigen::Vector3d::Zero())->isApprox(Eigen::Vector3d(0, 1, 2)));
  const absl::StatusOr<Eigen::Isometry3d> X = n.Pose("xyz", "rpy");
  ASSERT_TRUE(X.ok()) << X.status();
  EXPECT_TRUE((*X * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));
}

// One row per kind of bad value: the YAML, the typed read, and what the message says.
struct BadValue {
  std::string yaml;
  std::function<absl::Status(const ConfigNode&)> read;
  std::string says;
};

TEST(ConfigNodeTest, BadValuesNameTheKeyByItsPath) {
  const auto as_double = [](const ConfigNode& n) { return n.Double("fx", 0).status(); };
  const std::vector<BadValue> table = {
      {"{fx: fast}", as_double, "cameras[0].fx: must be a number, got 'fast'"},
      {"{fx: [1]}", as_double, "cameras[0].fx: must be a number, got 'a list or map'"},
      {"{fx: .nan}", as_double, "cameras[0].fx: must be finite"},
      {"{fx: -1}", [](const ConfigNode& n) { return n.Positive("fx", 1).status(); },
       "cameras[0].fx: must be > 0, got -1"},
      {"{fx: 2}", [](const ConfigNode& n) { return n.InRange("fx", 0.5, 0, 1).status(); },
       "cameras[0].fx: must be in [0, 1], got 2"},
      {"{fx: 2.5}", [](const ConfigNode& n) { return n.Int("fx", 0).status(); },
       "cameras[0].fx: must be an integer"},
      {"{fx: maybe}", [](const ConfigNode& n) { return n.Bool("fx", false).status(); },
       "cameras[0].fx: must be true or false"},
      {"{fx: [1, x]}", [](const ConfigNode& n) { return n.Doubles("fx", {}).status(); },
       "cameras[0].fx[1]: must be a finite number"},
      {"{fx: [1, 2]}",
       [](const ConfigNode& n) { return n.Vector3("fx", Eigen::Vector3d::Zero()).status(); },
       "cameras[0].fx: must have 3 numbers, got 2"},
  };
  for (const BadValue& bad : table) {
    const absl::Status s = bad.read(Node(bad.yaml));
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad.yaml;
    EXPECT_THAT(std::string(s.message()), HasSubstr("hardware_gateway." + bad.says)) << bad.yaml;
  }
}

TEST(ConfigNodeTest, UnknownKeysAreRefusedListingTheKnownOnes) {
  const ConfigNode n = Node("{fx: 1, fy: 2, fz: 3}");
  EXPECT_TRUE(n.CheckKeys({"fx", "fy", "fz"}).ok());
  const absl::Status s = n.CheckKeys({"fx", "fy"});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("unknown key 'fz' (expected: fx, fy)"));
  EXPECT_THAT(std::string(Node("[1, 2]").CheckKeys({}).message()), HasSubstr("must be a mapping"));
}

TEST(ConfigNodeTest, ReadInRangeStopsAtTheFirstKeyOutOfRange) {
  const ConfigNode n = Node("{a: 0.5, b: 9, c: 0.1}");
  double a = 0, b = 0, c = 0;
  const absl::Status s = n.ReadInRange({{"a", &a, 0, 1}, {"b", &b, 0, 1}, {"c", &c, 0, 1}});
  EXPECT_THAT(std::string(s.message()), HasSubstr("cameras[0].b: must be in [0, 1], got 9"));
  EXPECT_DOUBLE_EQ(a, 0.5);
  EXPECT_DOUBLE_EQ(c, 0);  // not read.
  EXPECT_EQ(n.Child("a").path(), "hardware_gateway.cameras[0].a");
}

}  // namespace
}  // namespace designate::config
