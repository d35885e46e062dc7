// designate-kinematics: the arm's model, goal pose, IK and paths (designate.v1.Kinematics).
#include <filesystem>

#include "services/chassis/service_main.h"
#include "services/kinematics/build.h"

int main(int argc, char** argv) {
  using namespace designate;
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-kinematics",
       .description = "Kinematics service: robot model, goal pose, inverse kinematics, paths",
       .default_listen = "127.0.0.1:50053",
       .config_sections = {"kinematics"},
       .build = [](const chassis::ChassisConfig& config) -> absl::StatusOr<chassis::ServiceBundle> {
         const std::string base_dir =
             config.source_path.empty()
                 ? ""
                 : std::filesystem::path(config.source_path).parent_path().string();
         absl::StatusOr<chassis::NamedService> service =
             kinematics_service::BuildKinematicsService(config.document, base_dir);
         if (!service.ok()) return service.status();
         chassis::ServiceBundle bundle;
         bundle.services.push_back(*std::move(service));
         return bundle;
       }});
}
