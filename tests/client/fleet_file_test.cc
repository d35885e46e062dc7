// The fleet file's rules (client/fleet.h): what a valid file gives, and each mistake's message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/fleet.h"

namespace designate::client {
namespace {

using ::testing::HasSubstr;

TEST(FleetFileTest, RobotsComeWithTheirAddressAndTlsFilesBesideTheFile) {
  absl::StatusOr<std::vector<FleetRobot>> fleet = ParseFleet(R"(robots:
  - {name: alpha, orchestrator: "10.0.0.2:50050"}
  - name: beta
    orchestrator: "10.0.0.3:50050"
    ca: certs/ca.pem
    cert: /etc/ocu/ocu.pem
    key: certs/ocu.key
  - {name: gamma, orchestrator: "10.0.0.4:50050", ca: a, cert: b, key: c, tls_name: g.lan}
)",
                                                             "/fleet");
  ASSERT_TRUE(fleet.ok()) << fleet.status();
  ASSERT_EQ(fleet->size(), 3u);
  EXPECT_EQ((*fleet)[0].channel.server, "10.0.0.2:50050");
  EXPECT_EQ((*fleet)[0].channel.ca, "");
  EXPECT_EQ((*fleet)[0].channel.server_name, "") << "plaintext: no certificate name";
  EXPECT_EQ((*fleet)[1].channel.ca, "/fleet/certs/ca.pem");
  EXPECT_EQ((*fleet)[1].channel.cert, "/etc/ocu/ocu.pem") << "absolute paths stay";
  EXPECT_EQ((*fleet)[1].channel.server_name, "beta") << "the certificate must carry the name";
  EXPECT_EQ((*fleet)[2].channel.server_name, "g.lan");
  EXPECT_EQ(FindRobot(*fleet, "beta")->channel.server, "10.0.0.3:50050");
  EXPECT_THAT(FindRobot(*fleet, "delta").status().message(),
              HasSubstr("no robot 'delta' (it has: alpha, beta, gamma)"));
}

TEST(FleetFileTest, MistakesAreNamed) {
  const struct {
    const char* yaml;
    const char* says;
  } cases[] = {
      {"robots: []", "needs a 'robots' list"},
      {"{robots: [{name: a, orchestrator: 'x:1'}, {name: a, orchestrator: 'y:1'}]}",
       "names robot 'a' twice (entries 1 and 2)"},
      {"{robots: [{orchestrator: 'x:1'}]}", "fleet entry 1 has no 'name'"},
      {"{robots: [{name: a}]}", "fleet entry 1 ('a') has no 'orchestrator'"},
      {"{robots: [{name: a, orchestrator: 'x:1', cert: c}]}", "got 1"},
      {"{robots: [{name: [1, 2], orchestrator: 'x:1'}]}", "'name' is not text"},
      {"{robots: [{name: \"a\\nb\", orchestrator: 'x:1'}]}", "control character"},
      {"robots: [unclosed", "not YAML"},
      {"{robots: [7]}", "fleet entry 1 is not a map"},
      {"{robots: [{name: a, orchestrator: 'x:1', cer: c}]}", "fleet entry 1: unknown key 'cer'"},
      {"{robot: [{name: a, orchestrator: 'x:1'}]}", "the fleet file: unknown key 'robot'"},
  };
  for (const auto& c : cases) {
    absl::StatusOr<std::vector<FleetRobot>> fleet = ParseFleet(c.yaml, "");
    EXPECT_EQ(fleet.status().code(), absl::StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_THAT(fleet.status().message(), HasSubstr(c.says)) << c.yaml;
  }
  EXPECT_EQ(LoadFleet("/nowhere/fleet.yaml").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace designate::client
