// The gateway's rig YAML (its hardware_gateway section) to a rig: never a crash. yaml-cpp throws
// on text that is not YAML, as the config loader's own parse does; the rig itself must not.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "hardware_gateway/rig.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  YAML::Node section;
  try {
    section = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const YAML::Exception&) {
    return 0;
  }
  // No file a fuzzed path names is read: relative paths resolve under a directory that is not
  // there, and absolute ones are the fuzzer's own business.
  (void)designate::hardware::BuildRig(section, "/nonexistent-designate-fuzz");
  return 0;
}
