// SCIP 2.0 replies (a Hokuyo lidar's): lines to a reply, a scan, parameters, sensor info.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "hardware_gateway/real/scip2_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace scip = designate::hardware::scip2;
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> lines = absl::StrSplit(text, '\n');
  for (bool parameters : {false, true}) {
    absl::StatusOr<scip::Reply> reply = scip::ParseReply(lines, parameters);
    if (!reply.ok()) continue;
    (void)scip::DecodeScan(*reply);
    (void)scip::ParseParameters(reply->data);
    (void)scip::ParseSensorInfo(reply->data, reply->data);
    (void)scip::StatusMeaning(reply->echo.substr(0, 2), reply->status);
  }
  (void)scip::Decode(text.substr(0, 4));
  return 0;
}
