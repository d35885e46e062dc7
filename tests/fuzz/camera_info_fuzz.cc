// A ROS camera_info YAML to a calibration (and through CameraModel::Create).
#include <cstddef>
#include <cstdint>

#include "libs/camera/camera_info_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)designate::camera::ParseCameraInfoYaml(
      absl::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  return 0;
}
