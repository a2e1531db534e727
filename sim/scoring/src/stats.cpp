#include "saflip/sim/scoring/stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace saflip::sim {

double sorted_quantile(std::span<const double> sorted, double q) {
  if (sorted.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * f;
}

Stats compute_stats(std::span<const double> samples) {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const double s : samples) {
    if (std::isfinite(s)) {
      v.push_back(s);
    }
  }
  Stats st;
  st.count = v.size();
  if (v.empty()) {
    return st;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (const double s : v) {
    sum += s;
  }
  st.mean = sum / static_cast<double>(v.size());
  st.min = v.front();
  st.max = v.back();
  st.p5 = sorted_quantile(v, 0.05);
  st.median = sorted_quantile(v, 0.5);
  st.p95 = sorted_quantile(v, 0.95);
  st.p99 = sorted_quantile(v, 0.99);
  return st;
}

}  // namespace saflip::sim
