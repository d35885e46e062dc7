#pragma once

// Files compiled into the binaries so the default simulated rig runs from any directory with no
// files beside it: the rig's URDF and the built-in scenes (hardware_gateway/assets/).

#include "absl/strings/string_view.h"

namespace designate::hardware {

/// The text of an asset by its path under assets/ ("rigs/eod_rig.urdf"); empty when unknown.
absl::string_view EmbeddedAsset(absl::string_view name);

}  // namespace designate::hardware
