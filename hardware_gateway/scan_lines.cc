#include "hardware_gateway/scan_lines.h"

#include <algorithm>

namespace designate::hardware {

bool DeliverInLines(const std::vector<Eigen::Vector3f>& points, size_t max_points,
                    const std::function<ScanLine()>& header,
                    const std::function<bool(ScanLine)>& on_line) {
  max_points = std::max<size_t>(max_points, 1);
  size_t start = 0;
  do {
    ScanLine line = header();
    const size_t end = std::min(points.size(), start + max_points);
    line.p_SP_S.assign(points.begin() + start, points.begin() + end);
    if (!on_line(std::move(line))) return false;
    start = end;
  } while (start < points.size());
  return true;
}

}  // namespace designate::hardware
