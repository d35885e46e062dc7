// FLIR PTU ASCII replies: each line to a response, a limit report, a number.
#include <cstddef>
#include <cstdint>

#include "absl/strings/str_split.h"
#include "hardware_gateway/real/ptu_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace ptu = designate::hardware::ptu;
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    (void)ptu::ParseResponse(line);
    (void)ptu::IsLimitReport(line);
    (void)ptu::LastNumber(line);
  }
  return 0;
}
