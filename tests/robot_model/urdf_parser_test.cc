#include "libs/robot_model/urdf_parser.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "libs/robot_model/urdf_limits.h"
#include "tests/support/shared_data.h"

namespace designate::robot_model {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct SharedRobot {
  const char* file;
  const char* name;
  size_t links;   // <link> elements in the file.
  size_t joints;  // <joint> elements in the file.
  int positions;  // revolute, continuous and prismatic joints that are not mimics.
};

void PrintTo(const SharedRobot& robot, std::ostream* os) { *os << robot.file; }

class SharedRobotsTest : public ::testing::TestWithParam<SharedRobot> {};

TEST_P(SharedRobotsTest, LoadsWithTheFilesLinkAndJointCounts) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const SharedRobot& robot = GetParam();
  absl::StatusOr<RobotModel> model = LoadUrdfFile(testing::SharedRobot(robot.file));
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ(model->name(), robot.name);
  EXPECT_EQ(model->links().size(), robot.links);
  EXPECT_EQ(model->joints().size(), robot.joints);
  EXPECT_EQ(model->num_positions(), robot.positions);
}

// Counts read off the files (their <link> and <joint> elements).
INSTANTIATE_TEST_SUITE_P(
    All, SharedRobotsTest,
    ::testing::Values(SharedRobot{"ur5.urdf", "ur5_robot", 11, 10, 6},
                      SharedRobot{"kinova_jaco_j2n6s300.urdf", "j2n6s300", 16, 15, 12},
                      SharedRobot{"franka_panda_franka_description.urdf", "panda", 17, 16, 7},
                      SharedRobot{"kuka_iiwa14_drake_primitive_collision.urdf", "iiwa14", 11, 10,
                                  7}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(UrdfParserTest, MissingMeshesAreKeptAsFileNamesNotErrors) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  absl::StatusOr<RobotModel> model = LoadUrdfFile(testing::SharedRobot("ur5.urdf"));
  ASSERT_TRUE(model.ok()) << model.status();
  const Link& shoulder = model->link(*model->FindLink("shoulder_link"));
  ASSERT_FALSE(shoulder.collisions.empty());
  EXPECT_EQ(shoulder.collisions[0].kind, CollisionShape::Kind::kMesh);
  EXPECT_FALSE(shoulder.collisions[0].mesh_filename.empty());
}

TEST(UrdfParserTest, ReadsPrimitiveCollisionShapes) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  absl::StatusOr<RobotModel> model =
      LoadUrdfFile(testing::SharedRobot("kuka_iiwa14_drake_primitive_collision.urdf"));
  ASSERT_TRUE(model.ok()) << model.status();
  int cylinders = 0;
  for (const Link& link : model->links()) {
    for (const CollisionShape& shape : link.collisions) {
      if (shape.kind == CollisionShape::Kind::kCylinder) {
        ++cylinders;
        EXPECT_GT(shape.radius, 0);
        EXPECT_GT(shape.length, 0);
      }
    }
  }
  EXPECT_GT(cylinders, 0);
}

TEST(UrdfParserTest, UnreadableFileIsNotFound) {
  absl::StatusOr<RobotModel> model = LoadUrdfFile("/nonexistent/robot.urdf");
  EXPECT_EQ(model.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(model.status().message(), HasSubstr("/nonexistent/robot.urdf"));
}

struct BadUrdf {
  const char* case_name;
  const char* xml;
  const char* reason;  // a substring the message must contain.
};

void PrintTo(const BadUrdf& bad, std::ostream* os) { *os << bad.case_name; }

class BadUrdfTest : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(BadUrdfTest, IsInvalidArgumentWithTheReason) {
  absl::StatusOr<RobotModel> model = ParseUrdf(GetParam().xml);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(model.status().message(), HasSubstr(GetParam().reason)) << model.status();
}

constexpr char kTwoLinks[] = R"(<robot name="r"><link name="a"/><link name="b"/>)";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadUrdfTest,
    ::testing::Values(BadUrdf{"NotXml", "<robot name=\"r\"><link name=\"a\"></robot>",
                              "not well-formed XML"},
                      BadUrdf{"NotXmlAtAll", "this is not xml <", "not well-formed XML"},
                      BadUrdf{"NoRobotElement", "<?xml version=\"1.0\"?><model/>", "robot"},
                      BadUrdf{"NoLinks", "<robot name=\"r\"></robot>", "link"},
                      BadUrdf{"NoRootLink",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
                   <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)",
                              "no root link"},
                      BadUrdf{"DetachedCycle",
                              R"(<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
                   <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
                   <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)",
                              "cycle"},
                      BadUrdf{"Cycle",
                              R"(<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
                   <joint name="ja" type="fixed"><parent link="base"/><child link="a"/></joint>
                   <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
                   <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)",
                              "link 'a' is the child of two joints"},
                      BadUrdf{"RevoluteWithoutLimits",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="elbow" type="revolute"><parent link="a"/><child link="b"/>
                   <axis xyz="0 0 1"/></joint></robot>)",
                              "elbow"},
                      BadUrdf{"UnknownParentLink",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="j" type="fixed"><parent link="ghost"/><child link="b"/></joint></robot>)",
                              "ghost"},
                      BadUrdf{"NanInOrigin",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
                   <origin xyz="0 nan 0"/></joint></robot>)",
                              "nan"},
                      BadUrdf{"FloatingJoint",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                              "'free'"},
                      BadUrdf{"MimicOfUnknownJoint",
                              R"(<robot name="r"><link name="a"/><link name="b"/>
                   <joint name="m" type="continuous"><parent link="a"/><child link="b"/>
                   <mimic joint="nobody"/></joint></robot>)",
                              "nobody"}),
    [](const auto& param_info) { return std::string(param_info.param.case_name); });

std::string Nested(int depth) {
  std::string xml = "<robot name=\"r\"><link name=\"a\"><visual>";
  for (int i = 0; i < depth; ++i) xml += "<x>";
  for (int i = 0; i < depth; ++i) xml += "</x>";
  return xml + "</visual></link></robot>";
}

std::string Chain(int links) {
  std::string xml = "<robot name=\"r\">";
  for (int i = 0; i < links; ++i) absl::StrAppend(&xml, "<link name=\"l", i, "\"/>");
  for (int i = 1; i < links; ++i) {
    absl::StrAppend(&xml, "<joint name=\"j", i, "\" type=\"fixed\"><parent link=\"l", i - 1,
                    "\"/><child link=\"l", i, "\"/></joint>");
  }
  return xml + "</robot>";
}

// TinyXML recurses per element: this depth overflowed the stack of the process that parsed it.
TEST(UrdfLimitsTest, DeepNestingIsResourceExhaustedBeforeAnyParserRuns) {
  absl::StatusOr<RobotModel> model = ParseUrdf(Nested(200'000));
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(model.status().message(), HasSubstr("element nesting depth 33"));
  EXPECT_THAT(model.status().message(), HasSubstr("limit of 32"));
}

TEST(UrdfLimitsTest, NestingWithinTheLimitParses) { EXPECT_TRUE(ParseUrdf(Nested(20)).ok()); }

TEST(UrdfLimitsTest, MarkupInCommentsCdataAndAttributesIsNotNesting) {
  std::string xml = "<?xml version=\"1.0\"?><!DOCTYPE robot><robot name=\"r\"><!-- ";
  for (int i = 0; i < 100; ++i) xml += "<x>";
  xml += " --><link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry>";
  xml += "<material name=\"<x><x>\"/></visual></link></robot>";
  EXPECT_TRUE(CheckUrdfLimits(xml).ok());
  EXPECT_TRUE(ParseUrdf(xml).ok()) << ParseUrdf(xml).status();
}

TEST(UrdfLimitsTest, TooManyLinksOrJointsOrBytesAreResourceExhausted) {
  EXPECT_TRUE(ParseUrdf(Chain(1000)).ok());
  absl::StatusOr<RobotModel> links = ParseUrdf(Chain(1001));
  EXPECT_EQ(links.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(links.status().message(), HasSubstr("link count 1001 is over the limit of 1000"));
  // The file's own count, not the first one over the limit.
  EXPECT_THAT(CheckUrdfLimits(Chain(20), {.max_joints = 10}).message(),
              HasSubstr("joint count 19 is over the limit of 10"));
  EXPECT_THAT(CheckUrdfLimits(Chain(3000)).message(),
              HasSubstr("link count 3000 is over the limit of 1000"));
  EXPECT_THAT(CheckUrdfLimits(std::string(100, ' '), {.max_bytes = 99}).message(),
              HasSubstr("size in bytes 100 is over the limit of 99"));
}

// Text with angle brackets that is not XML (no element name after '<') is not "nesting": the
// parser refuses it as what it is.
TEST(UrdfLimitsTest, TextThatIsNotXmlIsLeftToTheParser) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += "1 < 2 > 0 ";
  EXPECT_TRUE(CheckUrdfLimits(text).ok());
  const absl::Status parsed = ParseUrdf(text).status();
  EXPECT_EQ(parsed.code(), absl::StatusCode::kInvalidArgument) << parsed;
  EXPECT_THAT(std::string(parsed.message()), Not(HasSubstr("nesting")));
}

TEST(UrdfLimitsTest, UnclosedMarkupIsLeftToTheParser) {
  for (const char* xml : {"<robot name=\"r\"><!-- never closed", "<robot name=\"r", "<", "</"}) {
    EXPECT_TRUE(CheckUrdfLimits(xml).ok()) << xml;
    EXPECT_EQ(ParseUrdf(xml).status().code(), absl::StatusCode::kInvalidArgument) << xml;
  }
}

}  // namespace
}  // namespace designate::robot_model
