#pragma once

// Draws a designation onto the frame it was made on: the clicked pixel, and the estimated and
// refined POIs projected back through the camera's model at the frame's capture pose.

#include <string>

#include "absl/status/statusor.h"
#include "designate/v1/orchestrator.pb.h"

namespace designate::client {

/// PNG or JPEG bytes (by `file_name`'s extension) of `jpeg` with the overlay.
absl::StatusOr<std::string> AnnotateDesignation(const std::string& jpeg, const v1::Pixel& clicked,
                                                const v1::DesignateResult& result,
                                                const std::string& file_name);

}  // namespace designate::client
