#pragma once
// Summary statistics of a metric's samples. Quantiles interpolate linearly between order
// statistics (the common "type 7" definition: q at position q (n - 1) of the sorted samples).
// Host code: allocates a sorted copy; O(n log n); any thread.

#include <cstddef>
#include <limits>
#include <span>

namespace saflip::sim {

struct Stats {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();  // NaN fields when count == 0
  double min = std::numeric_limits<double>::quiet_NaN();
  double p5 = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
  double p95 = std::numeric_limits<double>::quiet_NaN();
  double p99 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// Statistics over the finite samples (non-finite ones are ignored).
Stats compute_stats(std::span<const double> samples);
/// Quantile q in [0, 1] of already sorted, finite samples; NaN when empty.
double sorted_quantile(std::span<const double> sorted, double q);

}  // namespace saflip::sim
