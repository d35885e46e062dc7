// Every server starts in-process with health SERVING and reflection describing its service.
#include "services/chassis/server.h"

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "client/probe.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "services/chassis/peer_channels.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/kinematics/build.h"
#include "services/orchestrator/orchestrator_service.h"
#include "services/perception/perception_service.h"

namespace designate {
namespace {

using ::testing::Contains;
using ::testing::IsSupersetOf;
constexpr std::chrono::milliseconds kTimeout(5000);

chassis::PeerChannels* TestPeers() {
  static chassis::PeerChannels peers;
  return &peers;
}

struct ServerCase {
  const char* name;
  std::function<std::vector<chassis::NamedService>()> build;
  std::vector<std::string> services;
};

void PrintTo(const ServerCase& server_case, std::ostream* os) { *os << server_case.name; }

std::vector<ServerCase> Cases() {
  auto kinematics = [] { return *kinematics_service::BuildKinematicsService(YAML::Node()); };
  return {
      {"HardwareGateway",
       [] {
         std::vector<chassis::NamedService> s;
         s.push_back(*gateway_service::BuildHardwareGatewayService(chassis::ChassisConfig{}));
         return s;
       },
       {"designate.v1.HardwareGateway"}},
      {"Perception",
       [] {
         std::vector<chassis::NamedService> s;
         s.push_back(*perception_service::BuildPerceptionService(YAML::Node(), "", nullptr));
         return s;
       },
       {"designate.v1.Perception"}},
      {"Kinematics",
       [kinematics] {
         std::vector<chassis::NamedService> s;
         s.push_back(kinematics());
         return s;
       },
       {"designate.v1.Kinematics"}},
      {"Orchestrator",
       [] {
         std::vector<chassis::NamedService> s;
         s.push_back(*orchestrator_service::BuildOrchestratorService(
             YAML::Load("orchestrator: {audit_db: \":memory:\"}"), "", TestPeers()));
         return s;
       },
       {"designate.v1.Orchestrator"}},
      {"AllInOne",
       [kinematics] {
         std::vector<chassis::NamedService> s;
         s.push_back(*gateway_service::BuildHardwareGatewayService(chassis::ChassisConfig{}));
         s.push_back(*perception_service::BuildPerceptionService(YAML::Node(), "", nullptr));
         s.push_back(kinematics());
         s.push_back(*orchestrator_service::BuildOrchestratorService(
             YAML::Load("orchestrator: {audit_db: \":memory:\"}"), "", TestPeers()));
         return s;
       },
       {"designate.v1.HardwareGateway", "designate.v1.Perception", "designate.v1.Kinematics",
        "designate.v1.Orchestrator"}},
  };
}

class ServerTest : public ::testing::TestWithParam<ServerCase> {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<chassis::RunningServer>> server =
        chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, GetParam().build());
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
  }
  std::unique_ptr<chassis::RunningServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

TEST_P(ServerTest, HealthIsServingForTheServerAndEachService) {
  EXPECT_EQ(*client::CheckHealth(channel_, "", kTimeout), "SERVING");
  for (const std::string& service : GetParam().services) {
    absl::StatusOr<std::string> health = client::CheckHealth(channel_, service, kTimeout);
    ASSERT_TRUE(health.ok()) << service << ": " << health.status();
    EXPECT_EQ(*health, "SERVING") << service;
  }
  EXPECT_EQ(client::CheckHealth(channel_, "designate.v1.NoSuchService", kTimeout).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_P(ServerTest, ReflectionListsAndDescribesItsServicesAndHealth) {
  absl::StatusOr<std::vector<std::string>> names =
      client::ListServicesByReflection(channel_, kTimeout);
  ASSERT_TRUE(names.ok()) << names.status();
  EXPECT_THAT(*names, IsSupersetOf(GetParam().services));
  EXPECT_THAT(*names, Contains("grpc.health.v1.Health"));
  std::vector<std::string> symbols = GetParam().services;
  symbols.push_back("grpc.health.v1.Health");  // what grpcurl needs to call the health check.
  for (const std::string& symbol : symbols) {
    absl::StatusOr<std::vector<std::string>> files =
        client::DescribeSymbolByReflection(channel_, symbol, kTimeout);
    ASSERT_TRUE(files.ok()) << symbol << ": " << files.status();
    EXPECT_FALSE(files->empty()) << symbol;
  }
  EXPECT_EQ(client::DescribeSymbolByReflection(channel_, "designate.v1.Nothing", kTimeout)
                .status()
                .code(),
            absl::StatusCode::kNotFound);
}

TEST_P(ServerTest, ShutdownMarksNotServingAndStopsAnswering) {
  server_->Shutdown();
  server_->Shutdown();  // idempotent.
  EXPECT_EQ(client::CheckHealth(channel_, "", std::chrono::milliseconds(500)).status().code(),
            absl::StatusCode::kUnavailable);
}

INSTANTIATE_TEST_SUITE_P(Servers, ServerTest, ::testing::ValuesIn(Cases()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(RunningServerTest, PortInUseIsUnavailable) {
  auto first = chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, {});
  ASSERT_TRUE(first.ok()) << first.status();
  auto second = chassis::RunningServer::Start({.listen_address = (*first)->address()}, {});
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(second.status().message()), ::testing::HasSubstr((*first)->address()));
}

// A directory of its own for a test's sockets, removed with what is in it.
class SocketDir {
 public:
  SocketDir() {
    std::string pattern = ::testing::TempDir() + "designate-sock-XXXXXX";
    path_ = ::mkdtemp(pattern.data()) ? pattern : "";
  }
  ~SocketDir() {
    if (!path_.empty()) std::filesystem::remove_all(path_);
  }
  std::string Address(const std::string& name) const { return "unix:" + path_ + "/" + name; }
  std::string Path(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

TEST(RunningServerTest, AUnixSocketServesItsOwnerAndGroupOnlyAndIsRemovedAtShutdown) {
  SocketDir dir;
  auto server = chassis::RunningServer::Start({.listen_address = dir.Address("gw.sock")}, {});
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_EQ((*server)->address(), dir.Address("gw.sock"));
  auto channel = grpc::CreateChannel(dir.Address("gw.sock"), grpc::InsecureChannelCredentials());
  EXPECT_TRUE(client::CheckHealth(channel, "", kTimeout).ok());
  struct stat info {};
  ASSERT_EQ(::stat(dir.Path("gw.sock").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660u);
  // A second server on the same socket is refused and the first keeps it.
  auto second = chassis::RunningServer::Start({.listen_address = dir.Address("gw.sock")}, {});
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(second.status().message()),
              ::testing::HasSubstr("a server is listening"));
  EXPECT_TRUE(client::CheckHealth(channel, "", kTimeout).ok());
  (*server)->Shutdown();
  EXPECT_FALSE(std::filesystem::exists(dir.Path("gw.sock")));
}

TEST(RunningServerTest, AStaleSocketIsReplacedAndAnythingElseIsLeftAlone) {
  SocketDir dir;
  {  // a socket bound and closed without unlinking, as a killed server leaves it.
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    const std::string path = dir.Path("stale.sock");
    std::memcpy(address.sun_path, path.data(), path.size());
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
    ::close(fd);
  }
  auto server = chassis::RunningServer::Start({.listen_address = dir.Address("stale.sock")}, {});
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_TRUE(client::CheckHealth(grpc::CreateChannel(dir.Address("stale.sock"),
                                                      grpc::InsecureChannelCredentials()),
                                  "", kTimeout)
                  .ok());
  std::ofstream(dir.Path("notes.txt")) << "keep me";
  auto on_a_file = chassis::RunningServer::Start({.listen_address = dir.Address("notes.txt")}, {});
  EXPECT_EQ(on_a_file.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(on_a_file.status().message()), ::testing::HasSubstr("not a socket"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.Path("notes.txt")));
  auto nowhere =
      chassis::RunningServer::Start({.listen_address = dir.Address("missing-dir/gw.sock")}, {});
  EXPECT_EQ(nowhere.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(nowhere.status().message()), ::testing::HasSubstr("missing-dir"));
}

// A boolean setting: true and false build the service, and any other value is INVALID_ARGUMENT
// naming the key. `build` builds the service with the setting at the value given.
void ExpectTrueOrFalse(
    const std::string& key,
    const std::function<absl::StatusOr<chassis::NamedService>(const std::string&)>& build) {
  for (const char* value : {"true", "false"})
    EXPECT_TRUE(build(value).ok()) << key << ": " << value;
  absl::StatusOr<chassis::NamedService> bad = build("maybe");
  ASSERT_FALSE(bad.ok()) << key;
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr(key));
}

TEST(OrchestratorSettingsTest, StopAtCornersIsTrueOrFalseAndABadValueNamesTheKey) {
  ExpectTrueOrFalse("stop_at_corners", [](const std::string& value) {
    return orchestrator_service::BuildOrchestratorService(
        YAML::Load("orchestrator: {audit_db: ':memory:', stop_at_corners: " + value + "}"), "",
        TestPeers());
  });
}

TEST(PerceptionSettingsTest, SelfFilterIsTrueOrFalseAndABadValueNamesTheKey) {
  ExpectTrueOrFalse("self_filter", [](const std::string& value) {
    return perception_service::BuildPerceptionService(
        YAML::Load("perception: {self_filter: " + value + "}"), "", nullptr);
  });
}

TEST(RunningServerTest, BadOptionsAreInvalidArguments) {
  EXPECT_EQ(chassis::RunningServer::Start({.listen_address = "localhost"}, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  for (const std::string& address :
       std::vector<std::string>{"unix:relative.sock", "unix:", "unix:/" + std::string(200, 'a')}) {
    const absl::Status status =
        chassis::RunningServer::Start({.listen_address = address}, {}).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << address;
    EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr("listen address")) << address;
  }
  EXPECT_EQ(
      chassis::RunningServer::Start({.listen_address = "127.0.0.1:0", .max_message_mb = 0}, {})
          .status()
          .code(),
      absl::StatusCode::kInvalidArgument);
}

TEST(RunningServerTest, CarriesMessagesLargerThanGrpcsDefaultLimit) {
  // A 6 MiB LoadRobot request (past gRPC's 4 MiB default): a URDF padded with a comment.
  auto kinematics = kinematics_service::BuildKinematicsService(YAML::Node());
  ASSERT_TRUE(kinematics.ok());
  std::vector<chassis::NamedService> services;
  services.push_back(*std::move(kinematics));
  auto server =
      chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
  ASSERT_TRUE(server.ok()) << server.status();
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  auto channel =
      grpc::CreateCustomChannel((*server)->address(), grpc::InsecureChannelCredentials(), args);
  v1::LoadRobotRequest request;
  request.set_urdf(
      "<robot name=\"big\"><!--" + std::string(6 << 20, 'x') +
      "--><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"continuous\">"
      "<parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0 0 1\"/></joint></robot>");
  request.set_tip_link("b");
  v1::LoadRobotResponse response;
  grpc::ClientContext context;
  grpc::Status status = v1::Kinematics::NewStub(channel)->LoadRobot(&context, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.robot_name(), "big");
}

}  // namespace
}  // namespace designate
