// URDF text to a RobotModel: never a crash, whatever the bytes.
#include <cstddef>
#include <cstdint>

#include "libs/robot_model/urdf_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)designate::robot_model::ParseUrdf(
      absl::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
