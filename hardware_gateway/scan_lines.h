#pragma once

// Handing a whole frame (a depth image, a lidar revolution, a recording) to a RangeSensor's
// on_line callback as several ScanLines, so no stream message grows with the frame.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "hardware_gateway/devices.h"

namespace designate::hardware {

/// Splits `points` into lines of at most `max_points` (one empty line when there are none), each
/// started by `header()` (its stamp, pose and joints), and hands them to `on_line` in order. False
/// as soon as `on_line` returns false (the caller ends the sweep CANCELLED).
bool DeliverInLines(const std::vector<Eigen::Vector3f>& points, size_t max_points,
                    const std::function<ScanLine()>& header,
                    const std::function<bool(ScanLine)>& on_line);

}  // namespace designate::hardware
