// The perception service's configuration: the `perception` section (docs/perception.md).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/assets.h"
#include "libs/config/config_node.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/urdf_parser.h"
#include "services/perception/perception_service.h"

namespace designate::perception_service {
namespace {

using config::ConfigNode;

/// The URDF of `perception.urdf_file`, resolved against the config's folder.
absl::StatusOr<std::string> UrdfText(const std::string& path, const std::string& base_dir) {
  std::string resolved = path;
  if (!base_dir.empty() && !std::filesystem::path(resolved).is_absolute()) {
    resolved = (std::filesystem::path(base_dir) / resolved).string();
  }
  std::ifstream file(resolved);
  if (!file)
    return absl::NotFoundError(
        absl::StrCat("perception.urdf_file: file '", resolved, "' cannot be read"));
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// A fixed robot: the config's URDF (frames from the perception section, the map frame by
/// default its arm_base_link, else its root), or without a gateway the built-in rig's.
absl::StatusOr<std::unique_ptr<robot_model::RobotModel>> FixedRobot(
    const std::string& urdf_file, const std::string& base_dir, v1::RobotDescription* described) {
  absl::StatusOr<std::string> urdf = urdf_file.empty()
                                         ? std::string(hardware::EmbeddedAsset("rigs/eod_rig.urdf"))
                                         : UrdfText(urdf_file, base_dir);
  if (!urdf.ok()) return urdf.status();
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(*urdf);
  if (!model.ok()) {
    return absl::Status(model.status().code(),
                        absl::StrCat("perception.urdf_file: ", model.status().message()));
  }
  if (urdf_file.empty()) {  // the built-in rig's frames.
    described->set_arm_base_link("arm_base_link");
    described->add_ptu_joint_names("ptu_pan");
    described->add_ptu_joint_names("ptu_tilt");
    v1::DeviceInfo* lidar = described->add_devices();
    lidar->set_kind(v1::DeviceInfo::RANGE_SENSOR);
    lidar->set_frame_id("lidar_link");
  } else {
    described->set_arm_base_link(
        model->HasLink("arm_base_link") ? "arm_base_link" : model->link(model->root_link()).name);
  }
  return std::make_unique<robot_model::RobotModel>(*std::move(model));
}

const std::vector<std::string> kSettingsKeys = {"urdf_file",
                                                "map_frame",
                                                "resolution_m",
                                                "half_extent_m",
                                                "max_points",
                                                "max_cloud_points",
                                                "max_scan_age_s",
                                                "self_filter",
                                                "self_filter_padding_m",
                                                "mesh_capsule_radius_m",
                                                "pan_joint",
                                                "tilt_joint",
                                                "sensor_frame",
                                                "scan_margin_m",
                                                "max_unseen_near_m",
                                                "description_wait_s",
                                                "description_poll_s",
                                                "stream_rate_hz",
                                                "rolling_window_s",
                                                "max_points_per_voxel"};

// The positive sizes and margins, and the counts read as numbers.
absl::Status ReadSizes(const config::ConfigNode& node, PerceptionSettings* s) {
  struct Number {
    const char* key;
    double* value;
    bool allow_zero;
  };
  double max_points = static_cast<double>(s->map.max_points),
         max_cloud = static_cast<double>(s->max_cloud_points);
  for (const Number& n :
       {Number{"resolution_m", &s->map.resolution_m, false},
        Number{"half_extent_m", &s->map.half_extent_m, false},
        Number{"max_points", &max_points, false}, Number{"max_cloud_points", &max_cloud, false},
        Number{"max_scan_age_s", &s->map.max_scan_age_s, true},
        Number{"self_filter_padding_m", &s->filter.padding_m, true},
        Number{"mesh_capsule_radius_m", &s->filter.mesh_capsule_radius_m, false},
        Number{"scan_margin_m", &s->scan_margin_m, true},
        Number{"max_unseen_near_m", &s->max_unseen_near_m, true}}) {
    absl::StatusOr<double> v = node.Positive(n.key, *n.value, n.allow_zero);
    if (!v.ok()) return v.status();
    *n.value = *v;
  }
  absl::StatusOr<double> per_voxel =
      node.InRange("max_points_per_voxel", s->map.max_points_per_voxel, 0, 1e6);
  if (!per_voxel.ok()) return per_voxel.status();
  s->map.max_points_per_voxel = static_cast<uint32_t>(*per_voxel);
  s->map.max_points = static_cast<uint64_t>(max_points);
  s->max_cloud_points = static_cast<uint64_t>(max_cloud);
  return absl::OkStatus();
}

// How long and how often: the description's patience and poll, the stream's rate and window.
absl::Status ReadTimings(const config::ConfigNode& node, PerceptionSettings* s) {
  for (const auto& [key, value] : {std::pair{"description_wait_s", &s->description_patience},
                                   std::pair{"description_poll_s", &s->description_poll}}) {
    absl::StatusOr<double> seconds = node.InRange(key, value->count() / 1e3, 0.01, 3600);
    if (!seconds.ok()) return seconds.status();
    *value = std::chrono::milliseconds(static_cast<int64_t>(*seconds * 1e3));
  }
  return node.ReadInRange({{"stream_rate_hz", &s->stream_rate_hz, 0.01, 100},
                           {"rolling_window_s", &s->rolling_window_s, 0.01, 3600}});
}

// The robot's names the map uses, and whether to filter the robot out.
absl::Status ReadNames(const config::ConfigNode& node, PerceptionSettings* s) {
  absl::StatusOr<bool> self_filter = node.Bool("self_filter", s->self_filter);
  if (!self_filter.ok()) return self_filter.status();
  s->self_filter = *self_filter;
  for (const auto& [key, value] :
       {std::pair{"map_frame", &s->map_frame}, std::pair{"pan_joint", &s->pan_joint},
        std::pair{"tilt_joint", &s->tilt_joint}, std::pair{"sensor_frame", &s->sensor_frame}}) {
    absl::StatusOr<std::string> v = node.String(key, *value);
    if (!v.ok()) return v.status();
    *value = *v;
  }
  return absl::OkStatus();
}

absl::Status ReadSettings(const config::ConfigNode& node, PerceptionSettings* s) {
  if (!node.node() || node.node().IsNull()) return absl::OkStatus();
  for (const auto read :
       {+[](const config::ConfigNode&n, PerceptionSettings*) { return n.CheckKeys(kSettingsKeys); },
        &ReadSizes, &ReadTimings, &ReadNames}) {
    if (absl::Status st = read(node, s); !st.ok()) return st;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<chassis::NamedService> BuildPerceptionService(const YAML::Node& document,
                                                             const std::string& base_dir,
                                                             const chassis::PeerChannels* peers) {
  try {
    const config::ConfigNode node(
        document.IsMap() && document["perception"] ? document["perception"] : YAML::Node(),
        "perception");
    PerceptionSettings settings;
    if (absl::Status s = ReadSettings(node, &settings); !s.ok()) return s;
    absl::StatusOr<std::string> urdf_file = node.String("urdf_file", "");
    if (!urdf_file.ok()) return urdf_file.status();
    absl::StatusOr<std::unique_ptr<perception::VoxelMap>> map =
        perception::VoxelMap::Create(settings.map);
    if (!map.ok())
      return absl::InvalidArgumentError(absl::StrCat("perception: ", map.status().message()));
    // The robot: the config's own URDF, else the gateway's description (the source of truth),
    // else (no gateway at all) the built-in rig.
    std::unique_ptr<robot_model::RobotModel> model;
    v1::RobotDescription described;
    if (!urdf_file->empty() || peers == nullptr) {
      absl::StatusOr<std::unique_ptr<robot_model::RobotModel>> fixed =
          FixedRobot(*urdf_file, base_dir, &described);
      if (!fixed.ok()) return fixed.status();
      model = *std::move(fixed);
    }
    auto service = std::make_unique<PerceptionService>(std::move(model), described,
                                                       std::move(settings), *std::move(map), peers);
    // A fixed robot is taken (frames, self-filter) by the service itself: its refusal ends the
    // start here, through the same checks a gateway's description meets.
    if (absl::Status s = service->fixed_robot_status(); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("perception: ", s.message()));
    }
    PerceptionService* raw = service.get();
    return chassis::NamedService{v1::Perception::service_full_name(), std::move(service),
                                 [raw] { raw->StopBackgroundWork(); }};
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("section 'perception': ", e.what()));
  }
}

}  // namespace designate::perception_service
