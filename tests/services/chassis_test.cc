#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "proto/wire/status.h"
#include "services/chassis/config.h"
#include "services/chassis/peer_channels.h"

namespace designate::chassis {
namespace {

using ::testing::HasSubstr;

TEST(StatusMappingTest, EveryCanonicalCodeAndMessageSurvivesTheRoundTrip) {
  for (int code = 0; code <= 16; ++code) {
    const absl::Status status(static_cast<absl::StatusCode>(code), code == 0 ? "" : "why");
    const grpc::Status grpc_status = wire::ToGrpcStatus(status);
    EXPECT_EQ(static_cast<int>(grpc_status.error_code()), code);
    const absl::Status back = wire::FromGrpcStatus(grpc_status, "perception");
    EXPECT_EQ(back.code(), status.code());
    if (code != 0) {
      EXPECT_EQ(grpc_status.error_message(), "why");
      EXPECT_EQ(back.message(), "perception: why");
    }
  }
}

TEST(StatusMappingTest, NoPeerKeepsTheMessageAndUnknownCodesAreUnknown) {
  EXPECT_EQ(wire::FromGrpcStatus(grpc::Status(grpc::StatusCode::NOT_FOUND, "no such camera")),
            absl::NotFoundError("no such camera"));
  EXPECT_TRUE(wire::StatusFromCode(0, "ignored").ok());
  EXPECT_EQ(wire::StatusFromCode(5, "gone"), absl::NotFoundError("gone"));
  for (int code : {-1, 17, 1000}) {
    const absl::Status status = wire::StatusFromCode(code, "odd");
    EXPECT_EQ(status.code(), absl::StatusCode::kUnknown);
    EXPECT_THAT(std::string(status.message()), HasSubstr(std::to_string(code)));
  }
}

class ConfigFileTest : public ::testing::Test {
 protected:
  // A file of this test's own: ctest runs tests in parallel processes.
  std::string Write(const std::string& text) {
    const std::string path = ::testing::TempDir() + "/config_test_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                             std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(ConfigFileTest, ReadsServerAndPeerSections) {
  ChassisConfig config;
  ASSERT_TRUE(LoadConfigFile(Write("server:\n  listen: 0.0.0.0:6000\n  max_message_mb: 8\n"
                                   "  log_level: debug\npeers:\n  perception: 10.0.0.2:50052\n"),
                             {"peers"}, &config)
                  .ok());
  EXPECT_EQ(config.server.listen_address, "0.0.0.0:6000");
  EXPECT_EQ(config.server.max_message_mb, 8);
  EXPECT_EQ(config.log_level, "debug");
  EXPECT_EQ(config.peers.perception, "10.0.0.2:50052");
  EXPECT_EQ(config.peers.gateway, "127.0.0.1:50051");  // defaults stay.
  EXPECT_TRUE(config.Validate().ok());
}

TEST_F(ConfigFileTest, ErrorsNameTheFileAndTheProblemAndChangeNothing) {
  ChassisConfig config;
  struct Case {
    std::string text, reason;
  };
  for (const Case& c : std::vector<Case>{
           {"server:\n  lisen: x\n", "unknown key 'lisen' in section 'server'"},
           {"sever:\n  listen: x\n", "unknown key 'sever' in the file"},
           {"peers:\n  gateway: x\n", "unknown key 'peers'"},  // not accepted by this program.
           {"server:\n  max_message_mb: lots\n",
            "server.max_message_mb must be an integer, got 'lots'"},
           {"server:\n  client_timeout_s: soon\n",
            "server.client_timeout_s must be a number, got 'soon'"},
           {"server:\n  listen: [1, 2]\n", "server.listen must be text, got a list or map"},
           {"server: [1, 2\n", "end of sequence"},
           {"- just a list\n", "must be a mapping"},
       }) {
    const std::string path = Write(c.text);
    absl::Status status = LoadConfigFile(path, {}, &config);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.reason)) << c.text;
    EXPECT_THAT(std::string(status.message()), HasSubstr(path));
  }
  EXPECT_EQ(config.server.listen_address, ChassisConfig().server.listen_address);
  EXPECT_EQ(LoadConfigFile("/nonexistent/config.yaml", {}, &config).code(),
            absl::StatusCode::kNotFound);
}

TEST(ChassisConfigTest, ValidateNamesTheBadValue) {
  ChassisConfig config;
  config.log_level = "loud";
  EXPECT_THAT(std::string(config.Validate().message()), HasSubstr("'loud'"));
  config = {};
  config.peers.kinematics = "";
  EXPECT_THAT(std::string(config.Validate().message()), HasSubstr("'kinematics'"));
  config = {};
  config.server.listen_address = "no-port";
  EXPECT_THAT(std::string(config.Validate().message()), HasSubstr("'no-port'"));
  // The same mistake on the internal address is the same error (and the same exit code, 2).
  for (const std::string address : {"unix:relative.sock", "no-port"}) {
    config = {};
    config.server.listen_address = address;
    const absl::Status on_listen = config.Validate();
    config = {};
    config.internal_listen = address;
    const absl::Status on_internal = config.Validate();
    EXPECT_EQ(on_internal.code(), on_listen.code()) << address;
    EXPECT_EQ(on_internal.code(), absl::StatusCode::kInvalidArgument) << address;
    EXPECT_THAT(std::string(on_internal.message()), HasSubstr("server.internal_listen")) << address;
  }
}

// An internal service on an address beyond the machine, with no client names to check, is open to
// whoever reaches it: the server says so at start. The orchestrator alone, or a loopback address,
// is not.
TEST(RolesWarningTest, NamesAnInternalServiceOpenBeyondTheLoopback) {
  ServerOptions options;
  const std::vector<std::string> gateway = {"designate.v1.HardwareGateway"};
  options.listen_address = "0.0.0.0:50051";
  EXPECT_THAT(RolesWarning(options, gateway),
              HasSubstr("designate.v1.HardwareGateway on 0.0.0.0:50051 in plaintext"));
  EXPECT_EQ(RolesWarning(options, {"designate.v1.Orchestrator"}), "");
  options.tls = wire::TlsPem{};
  EXPECT_THAT(RolesWarning(options, gateway), HasSubstr("no server.tls.allowed_clients"));
  options.tls->allowed_clients = {"orchestrator"};
  EXPECT_EQ(RolesWarning(options, gateway), "");
  options.tls.reset();
  for (const char* loopback :
       {"127.0.0.1:50051", "[::1]:50051", "localhost:50051", "", "unix:/run/designate/gw.sock"}) {
    options.listen_address = loopback;
    EXPECT_EQ(RolesWarning(options, gateway), "") << loopback;
  }
}

TEST(PeerChannelsTest, UnsetPeerIsUnavailableNamingIt) {
  PeerChannels peers;
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = peers.Get(Peer::kPerception);
  EXPECT_EQ(channel.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(channel.status().message()), HasSubstr("perception"));
  PeerChannels connected(PeerAddresses{});
  EXPECT_TRUE(connected.Get(Peer::kGateway).ok());
}

}  // namespace
}  // namespace designate::chassis
