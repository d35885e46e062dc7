// A PCD file's header (and, for binary data, its size): CheckPcdFile reads a path, so each input
// is written to one scratch file first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "hardware_gateway/replay/pcd_header.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/designate_pcd_fuzz_" + std::to_string(getpid()) + ".pcd";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  designate::hardware::PcdShape shape;
  (void)designate::hardware::CheckPcdFile(path, &shape);
  return 0;
}
