#include "saflip/rt/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace saflip::rt {

std::size_t LatencyHistogram::bin_of(std::int64_t duration_us) {
  if (duration_us <= 0) {
    return 0;
  }
  const auto v = static_cast<std::uint64_t>(duration_us);
  if (v < kLinearBins) {
    return static_cast<std::size_t>(v);
  }
  if (v >= static_cast<std::uint64_t>(kOverflowUs)) {
    return kBins;  // the overflow bin, kept apart
  }
  // v in [1024, 2^20): shift >= 1 brings it into [512, 1024), the octave's 512 sub-bins.
  const auto shift = static_cast<std::size_t>(std::bit_width(v)) - 10;
  const auto sub = static_cast<std::size_t>(v >> shift) - kBinsPerOctave;
  return kLinearBins + (shift - 1) * kBinsPerOctave + sub;
}

std::int64_t LatencyHistogram::bin_upper_us(std::size_t bin) {
  if (bin < kLinearBins) {
    return static_cast<std::int64_t>(bin);
  }
  if (bin >= kBins) {
    return kOverflowUs;
  }
  const std::size_t octave = (bin - kLinearBins) / kBinsPerOctave;  // 0 for [1024, 2048)
  const std::size_t sub = (bin - kLinearBins) % kBinsPerOctave;
  const std::size_t shift = octave + 1;
  const std::uint64_t lower = static_cast<std::uint64_t>(kBinsPerOctave + sub) << shift;
  return static_cast<std::int64_t>(lower + (std::uint64_t{1} << shift) - 1);
}

void LatencyHistogram::record(std::int64_t duration_ns) {
  const std::int64_t ns = std::max<std::int64_t>(duration_ns, 0);
  const std::size_t bin = bin_of(ns / 1000);
  if (bin < kBins) {
    ++bins_[bin];
  } else {
    ++overflow_;
  }
  ++count_;
  max_ns_ = std::max(max_ns_, ns);
}

void LatencyHistogram::reset() {
  bins_.fill(0);
  overflow_ = 0;
  count_ = 0;
  max_ns_ = 0;
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  for (std::size_t b = 0; b < kBins; ++b) {
    bins_[b] += other.bins_[b];
  }
  overflow_ += other.overflow_;
  count_ += other.count_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

namespace {

// Smallest rank (1-based) whose sample is the q-quantile: ceil(q * n), at least 1.
std::uint64_t rank_of(double q, std::uint64_t n) {
  const double r = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n));
  return std::clamp<std::uint64_t>(static_cast<std::uint64_t>(r), 1, n);
}

}  // namespace

std::int64_t LatencyHistogram::quantile_ns(double q) const {
  if (count_ == 0) {
    return 0;
  }
  const std::uint64_t rank = rank_of(q, count_);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= rank) {
      // The bin's last nanosecond: a sample of 5.9 us is in bin 5, whose upper edge is 5999 ns.
      return std::min(bin_upper_us(b) * 1000 + 999, max_ns_);
    }
  }
  return max_ns_;  // in the overflow bin
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_;
  s.max_ns = max_ns_;
  if (count_ == 0) {
    return s;
  }
  const std::uint64_t r50 = rank_of(0.50, count_);
  const std::uint64_t r99 = rank_of(0.99, count_);
  bool have50 = false;
  std::uint64_t seen = 0;
  s.p50_ns = max_ns_;
  s.p99_ns = max_ns_;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    const std::int64_t edge = std::min(bin_upper_us(b) * 1000 + 999, max_ns_);
    if (!have50 && seen >= r50) {
      s.p50_ns = edge;
      have50 = true;
    }
    if (seen >= r99) {
      s.p99_ns = edge;
      break;
    }
  }
  return s;
}

}  // namespace saflip::rt
