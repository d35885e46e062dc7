#pragma once

// Re-encoding camera frames (OpenCV stays inside the .cc).

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace designate::camera {

/// `encoded` (PNG or JPEG bytes) re-encoded for a file name's extension: ".png", ".jpg" or
/// ".jpeg" (JPEG input is returned unchanged then). INVALID_ARGUMENT for another extension or
/// bytes that do not decode.
absl::StatusOr<std::string> EncodeForFile(const std::string& encoded, absl::string_view file_name);

}  // namespace designate::camera
