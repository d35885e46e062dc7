#pragma once

// A strict check of a PCD file's header and size before PCL reads it: PCL 1.13's reader
// crashes on some malformed files (a file with no header at all, for one), and a replay file a
// user points at must give a one-line error instead.

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace designate::hardware {

/// OK when `path` has a complete PCD v0.7 header (FIELDS, SIZE, TYPE, COUNT agree; WIDTH x
/// HEIGHT = POINTS; DATA ascii, binary or binary_compressed) and, for binary data, enough bytes.
/// INVALID_ARGUMENT naming the file and the problem otherwise; NOT_FOUND when it cannot be read.
absl::Status CheckPcdFile(const std::string& path);

}  // namespace designate::hardware
