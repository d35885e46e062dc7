#pragma once

// Order statistics for the benchmarks' tables.

#include <algorithm>
#include <cmath>
#include <vector>

namespace designate::bench {

/// The q-quantile of `values` (0.5 the median, 0.95 the p95) by nearest rank: the sorted value at
/// round(q * (n - 1)). NaN for no values.
inline double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double rank = std::round(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  return values[static_cast<size_t>(rank)];
}

inline double Median(std::vector<double> values) { return Quantile(std::move(values), 0.5); }

}  // namespace designate::bench
