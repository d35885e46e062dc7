#include "services/kinematics/build.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "services/kinematics/kinematics_service.h"

namespace designate::kinematics_service {
namespace {

absl::StatusOr<v1::LoadRobotRequest> ReadSection(const YAML::Node& section,
                                                 const std::string& base_dir) {
  v1::LoadRobotRequest request;
  for (const auto& entry : section) {
    const std::string key = entry.first.as<std::string>();
    if (key != "urdf_file" && key != "base_link" && key != "tip_link" && key != "pitch_method" &&
        key != "pitch_value") {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown key '", key,
                       "' in section 'kinematics' (expected: urdf_file, base_link, tip_link, "
                       "pitch_method, pitch_value)"));
    }
  }
  if (!section["urdf_file"] || !section["tip_link"]) {
    return absl::InvalidArgumentError("section 'kinematics' needs urdf_file and tip_link");
  }
  const std::filesystem::path configured = section["urdf_file"].as<std::string>();
  const std::string path = configured.is_absolute() || base_dir.empty()
                               ? configured.string()
                               : (std::filesystem::path(base_dir) / configured).string();
  std::ifstream file(path);
  if (!file)
    return absl::NotFoundError(absl::StrCat("kinematics.urdf_file '", path, "' cannot be read"));
  std::ostringstream text;
  text << file.rdbuf();
  request.set_urdf(text.str());
  request.set_tip_link(section["tip_link"].as<std::string>());
  if (section["base_link"]) request.set_base_link(section["base_link"].as<std::string>());
  if (section["pitch_method"]) {
    const int method = section["pitch_method"].as<int>();
    if (method != 1 && method != 2) {
      return absl::InvalidArgumentError(
          absl::StrCat("kinematics.pitch_method must be 1 or 2, got ", method));
    }
    request.mutable_end_effector()->set_pitch_method(
        static_cast<v1::EndEffectorDescription::PitchMethod>(method));
  }
  if (section["pitch_value"]) {
    request.mutable_end_effector()->set_pitch_value(section["pitch_value"].as<double>());
  }
  return request;
}

}  // namespace

absl::StatusOr<chassis::NamedService> BuildKinematicsService(const YAML::Node& document,
                                                             const std::string& base_dir) {
  const std::string name = v1::Kinematics::service_full_name();
  if (!document.IsMap() || !document["kinematics"]) {
    return chassis::NamedService{name, std::make_unique<KinematicsService>()};
  }
  const YAML::Node section = document["kinematics"];
  if (!section.IsMap()) return absl::InvalidArgumentError("section 'kinematics' must be a mapping");
  try {
    absl::StatusOr<v1::LoadRobotRequest> request = ReadSection(section, base_dir);
    if (!request.ok()) return request.status();
    absl::StatusOr<std::unique_ptr<LoadedArm>> arm = LoadArm(*request);
    if (!arm.ok()) {
      return absl::Status(arm.status().code(),
                          absl::StrCat("kinematics.urdf_file: ", arm.status().message()));
    }
    return chassis::NamedService{name, std::make_unique<KinematicsService>(*std::move(arm))};
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("section 'kinematics': ", e.what()));
  }
}

}  // namespace designate::kinematics_service
