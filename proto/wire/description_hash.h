#pragma once

// The content hash of a robot description: who takes the description from the gateway (perception,
// the orchestrator) compares it to see whether the robot changed.

#include <string>

#include "designate/v1/hardware_gateway.pb.h"

namespace designate::wire {

/// 16 hex digits of FNV-1a over the description's deterministic serialisation, its own
/// content_hash field left out.
std::string ContentHash(const v1::RobotDescription& description);

}  // namespace designate::wire
