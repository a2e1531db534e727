// The executive's histograms: 1 us bins where cyclictest has them, log-spaced above, and
// percentiles that never under-state (rt_loop/executive latency_histogram.hpp).
#include <gtest/gtest.h>

#include <memory>

#include "saflip/rt/latency_histogram.hpp"

namespace {

using saflip::rt::LatencyHistogram;

TEST(LatencyHistogram, GivenBinLayout_ThenMicrosecondBinsBelow1024AndContiguousOctavesAbove) {
  EXPECT_EQ(LatencyHistogram::bin_of(0), 0U);
  EXPECT_EQ(LatencyHistogram::bin_of(-5), 0U);
  EXPECT_EQ(LatencyHistogram::bin_of(1023), 1023U);
  EXPECT_EQ(LatencyHistogram::bin_of(1024), 1024U);
  EXPECT_EQ(LatencyHistogram::bin_of(1025), 1024U);  // 2 us wide in [1024, 2048)
  EXPECT_EQ(LatencyHistogram::bin_of(2047), 1024U + 511U);
  EXPECT_EQ(LatencyHistogram::bin_of(2048), 1024U + 512U);
  EXPECT_EQ(LatencyHistogram::bin_of((std::int64_t{1} << 20) - 1), LatencyHistogram::kBins - 1);
  EXPECT_EQ(LatencyHistogram::bin_of(std::int64_t{1} << 20), LatencyHistogram::kBins);  // overflow
  // Every bin's upper edge is one below the next bin's first value: no gaps, no overlaps.
  for (std::size_t b = 0; b + 1 < LatencyHistogram::kBins; ++b) {
    const std::int64_t upper = LatencyHistogram::bin_upper_us(b);
    ASSERT_EQ(LatencyHistogram::bin_of(upper), b) << b;
    ASSERT_EQ(LatencyHistogram::bin_of(upper + 1), b + 1) << b;
  }
}

TEST(LatencyHistogram, GivenKnownSamples_ThenPercentilesAreTheirBinsUpperEdgesCappedAtMax) {
  auto h = std::make_unique<LatencyHistogram>();
  for (int i = 0; i < 97; ++i) {
    h->record(100'000);  // 100 us
  }
  h->record(800'000);
  h->record(800'400);
  h->record(900'000);
  const auto s = h->summary();
  EXPECT_EQ(s.count, 100U);
  EXPECT_EQ(s.p50_ns, 100'999);  // bin [100, 101) us, upper edge
  EXPECT_EQ(s.p99_ns, 800'999);  // the 99th of 100 samples is in bin 800 us
  EXPECT_EQ(s.max_ns, 900'000);
  EXPECT_EQ(h->quantile_ns(0.5), s.p50_ns);
  EXPECT_EQ(h->quantile_ns(0.99), s.p99_ns);
  EXPECT_EQ(h->quantile_ns(1.0), 900'000);  // capped at the exact maximum
}

TEST(LatencyHistogram, GivenLongDurations_ThenRelativeErrorBelowOneBinAndOverflowCounted) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(12'345'678);  // 12.3 ms: bins 32 us wide there, 0.2 %
  EXPECT_GE(h->quantile_ns(0.5), 12'345'678);
  h->reset();
  h->record(5'000'000'000);  // 5 s: past the last bin
  h->record(1'000);
  EXPECT_EQ(h->overflow(), 1U);
  EXPECT_EQ(h->count(), 2U);
  EXPECT_EQ(h->max_ns(), 5'000'000'000);
  EXPECT_EQ(h->quantile_ns(1.0), 5'000'000'000);
  EXPECT_EQ(h->quantile_ns(0.5), 1'999);  // the upper edge of bin [1, 2) us
}

TEST(LatencyHistogram, GivenTwoHalves_WhenMerged_ThenSameAsOneHistogramOfAll) {
  auto all = std::make_unique<LatencyHistogram>();
  auto a = std::make_unique<LatencyHistogram>();
  auto b = std::make_unique<LatencyHistogram>();
  for (int i = 0; i < 200; ++i) {
    const std::int64_t ns = (i * 7919 % 3000) * 1000 + (i % 2 == 0 ? 0 : 2'000'000'000);  // some overflow
    all->record(ns);
    (i < 120 ? *a : *b).record(ns);
  }
  a->merge(*b);
  EXPECT_EQ(a->count(), all->count());
  EXPECT_EQ(a->overflow(), all->overflow());
  EXPECT_EQ(a->max_ns(), all->max_ns());
  for (const double q : {0.1, 0.5, 0.9, 0.99, 1.0}) {
    EXPECT_EQ(a->quantile_ns(q), all->quantile_ns(q)) << q;
  }
}

TEST(LatencyHistogram, GivenEmpty_ThenZeros) {
  const auto h = std::make_unique<LatencyHistogram>();
  const auto s = h->summary();
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.p50_ns, 0);
  EXPECT_EQ(s.p99_ns, 0);
  EXPECT_EQ(s.max_ns, 0);
}

}  // namespace
