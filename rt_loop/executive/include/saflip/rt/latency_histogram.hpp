#pragma once
// A preallocated histogram of durations (wake-up latency, cycle time), filled once per cycle on
// the real-time thread and read for p50 / p99 / max without allocating.
//
// Bins (HDR-histogram style, in microseconds): 1 us wide below 1024 us - the resolution
// cyclictest's -h histogram has, so the figures compare directly - then each octave up to
// 2^20 us (about 1.05 s) in 512 bins (0.2 % wide), then one overflow bin. The exact maximum is
// kept beside the bins. A quantile is the upper edge of the bin holding it, capped at the maximum:
// it over-states by less than one bin, never under-states.
//
// Storage is inline (about 49 KiB): no allocation ever; the constructor writes every bin, so the
// pages are touched before the loop starts. Threading: one thread writes and reads; copy a
// summary() out to hand it to another thread.

#include <array>
#include <cstddef>
#include <cstdint>

namespace saflip::rt {

struct LatencySummary {
  std::uint64_t count = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
};

class LatencyHistogram {
 public:
  static constexpr std::size_t kLinearBins = 1024;                               // [0, 1024) us, 1 us each
  static constexpr std::size_t kBinsPerOctave = 512;                             // above: each octave in 512 bins
  static constexpr std::size_t kOctaves = 10;                                    // up to 2^20 us
  static constexpr std::size_t kBins = kLinearBins + kOctaves * kBinsPerOctave;  // + overflow
  static constexpr std::int64_t kOverflowUs = std::int64_t{1} << 20;

  LatencyHistogram() = default;

  /// Adds one duration; negative values count as 0. O(1), no allocation.
  void record(std::int64_t duration_ns);
  void reset();
  /// Adds every sample of `other` (a benchmark's runs in blocks, summed). O(bins), no allocation.
  void merge(const LatencyHistogram& other);

  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::int64_t max_ns() const { return max_ns_; }
  /// Samples that fell past the last bin (>= 2^20 us).
  [[nodiscard]] std::uint64_t overflow() const { return overflow_; }
  /// The q-quantile (0 < q <= 1), see the header comment; 0 when empty. O(bins), no allocation.
  [[nodiscard]] std::int64_t quantile_ns(double q) const;
  /// count, p50, p99 and max in one pass. O(bins), no allocation.
  [[nodiscard]] LatencySummary summary() const;

  /// Bin layout, public so tests and tools can state their expectations in bins.
  [[nodiscard]] static std::size_t bin_of(std::int64_t duration_us);
  /// Largest duration (us) that falls into `bin`.
  [[nodiscard]] static std::int64_t bin_upper_us(std::size_t bin);

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace saflip::rt
