#pragma once

// A strict check of a PCD file's header and size before PCL reads it: PCL 1.13's reader
// crashes on some malformed files (a file with no header at all, for one), and a replay file a
// user points at must give a one-line error instead.

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace designate::hardware {

/// What a PCD header says about its points.
struct PcdShape {
  long long width = 0, height = 0;  // height 1: unorganised.
  std::vector<std::string> fields;  // "x", "y", "z", "rgb", ...
  bool Has(const std::string& field) const;
};

/// OK when `path` has a complete PCD v0.7 header (FIELDS, SIZE, TYPE, COUNT agree; WIDTH x
/// HEIGHT = POINTS; DATA ascii, binary or binary_compressed) and, for binary data, enough bytes.
/// INVALID_ARGUMENT naming the file and the problem otherwise; NOT_FOUND when it cannot be read.
/// `shape`, when given, receives the header's size and fields.
absl::Status CheckPcdFile(const std::string& path, PcdShape* shape = nullptr);

}  // namespace designate::hardware
