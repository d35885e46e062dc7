#pragma once

// Limits on a URDF's text, checked before any XML parser sees it (docs/limits.md). TinyXML parses
// nested elements recursively, so a document nested tens of thousands of elements deep overflows
// the stack of whatever process parses it; the check is one linear pass with no recursion.
//
// Over a limit: RESOURCE_EXHAUSTED naming the limit and the value found. Text that is not XML is
// left to the parser (it says where).

#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace designate::robot_model {

struct UrdfLimits {
  size_t max_bytes = 8u << 20;  // the text; the largest URDFs we know of are under 1 MiB.
  int max_depth = 32;           // element nesting; a URDF needs about 6.
  size_t max_links = 1000;      // <link> elements under <robot>.
  size_t max_joints = 1000;     // <joint> elements under <robot>.
};

absl::Status CheckUrdfLimits(absl::string_view urdf_xml, const UrdfLimits& limits = {});

}  // namespace designate::robot_model
