// The organised index must equal brute force exactly on every cloud shape, allocate nothing after
// init, and count what it rejects (DESIGN 4.6).
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

#include "saflip/core/spatial_index.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/test/synthetic_scan.hpp"

namespace {

using saflip::core::Neighbour;
using saflip::core::OrganisedIndex;
using Cloud = std::vector<Eigen::Vector3f>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Organised {
  Cloud points;
  std::uint32_t rings;
  std::uint32_t columns;
};

Organised lidar_cloud(std::uint32_t rings, std::uint32_t columns, std::uint32_t seed) {
  saflip::test::SyntheticScanConfig cfg;
  cfg.rings = rings;
  cfg.columns = columns;
  cfg.seed = seed;
  return {saflip::test::make_lidar_scan(cfg), rings, columns};
}

Organised uniform_cloud(std::uint32_t n, std::uint32_t rings, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-20.0F, 20.0F);
  Cloud c(n);
  for (auto& p : c) {
    p = {u(rng), u(rng), u(rng)};
  }
  return {c, rings, n / rings};
}

Organised clustered_cloud(std::uint32_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> centre(-30.0F, 30.0F);
  std::normal_distribution<float> spread(0.0F, 0.2F);
  std::vector<Eigen::Vector3f> centres(5);
  for (auto& m : centres) {
    m = {centre(rng), centre(rng), centre(rng)};
  }
  Cloud c(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    c[i] = centres[(i / 37) % centres.size()] + Eigen::Vector3f(spread(rng), spread(rng), spread(rng));
  }
  return {c, 8, n / 8};
}

// Queries around and inside the cloud's extent, plus some exactly on points and far away.
Cloud queries_for(const Cloud& cloud, std::uint32_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(-1.0F);
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(1.0F);
  for (const auto& p : cloud) {
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3f pad = 0.2F * (hi - lo) + Eigen::Vector3f::Constant(1.0F);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.empty() ? 0 : cloud.size() - 1);
  Cloud q(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    if (i % 10 == 0 && !cloud.empty()) {
      q[i] = cloud[pick(rng)];  // on a point (or NaN: must be refused by both)
    } else if (i % 97 == 0) {
      q[i] = Eigen::Vector3f(1e4F, -1e4F, 3e3F);
    } else {
      const Eigen::Vector3f t(u(rng), u(rng), u(rng));
      q[i] = (lo - pad) + t.cwiseProduct(hi - lo + 2 * pad);
    }
  }
  return q;
}

void expect_matches_brute_force(const Organised& c, std::uint32_t queries, std::uint32_t seed) {
  OrganisedIndex index;
  ASSERT_TRUE(index.init(static_cast<std::uint32_t>(std::max<std::size_t>(c.points.size(), 1)),
                         std::max<std::uint32_t>(c.rings, 1)));
  ASSERT_TRUE(index.rebuild(c.points, c.rings, c.columns));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> radius(0.0F, 3.0F);
  std::uint32_t mismatches = 0;
  for (const Eigen::Vector3f& q : queries_for(c.points, queries, seed)) {
    Neighbour a;
    Neighbour b;
    const bool fa = index.nearest(q, a);
    const bool fb = saflip::core::brute_force_nearest(c.points, q, b);
    if (fa != fb || (fa && (a.distance_sq_m2 != b.distance_sq_m2 ||
                            saflip::core::distance_sq(c.points[a.index], q) != a.distance_sq_m2))) {
      ++mismatches;
    }
    const float r = radius(rng);
    if (index.any_within(q, r) != saflip::core::brute_force_any_within(c.points, q, r)) {
      ++mismatches;
    }
    // At the nearest distance itself the answer must be yes, just below it no.
    if (fa) {
      const float d = std::sqrt(a.distance_sq_m2);
      EXPECT_EQ(index.any_within(q, d), saflip::core::brute_force_any_within(c.points, q, d));
    }
  }
  EXPECT_EQ(mismatches, 0U);
}

TEST(OrganisedIndex, GivenLidarScansOnBumpyFace_When10kQueries_ThenEqualsBruteForce) {
  expect_matches_brute_force(lidar_cloud(16, 600, 1), 10'000, 11);
  expect_matches_brute_force(lidar_cloud(64, 96, 2), 10'000, 12);
  expect_matches_brute_force(lidar_cloud(7, 333, 3), 10'000, 13);  // ragged edge tiles
}

TEST(OrganisedIndex, GivenUniformCloud_When10kQueries_ThenEqualsBruteForce) {
  expect_matches_brute_force(uniform_cloud(2000, 1, 4), 10'000, 14);  // unorganised: 1 x N
  expect_matches_brute_force(uniform_cloud(3000, 60, 5), 10'000, 15);
}

TEST(OrganisedIndex, GivenClusteredCloud_When10kQueries_ThenEqualsBruteForce) {
  expect_matches_brute_force(clustered_cloud(4000, 6), 10'000, 16);
}

TEST(OrganisedIndex, GivenDuplicatePoints_When10kQueries_ThenEqualsBruteForce) {
  Organised c = uniform_cloud(2048, 16, 7);
  for (std::size_t i = 0; i < c.points.size(); i += 3) {
    c.points[i] = c.points[(i * 7) % 64];
  }
  expect_matches_brute_force(c, 10'000, 17);
}

TEST(OrganisedIndex, GivenCollinearPoints_When10kQueries_ThenEqualsBruteForce) {
  Cloud line(2000);
  for (std::size_t i = 0; i < line.size(); ++i) {
    const float t = static_cast<float>(i) * 0.01F;
    line[i] = {t, 2.0F * t, -t};
  }
  expect_matches_brute_force({line, 10, 200}, 10'000, 18);
}

TEST(OrganisedIndex, GivenAllPointsEqual_When10kQueries_ThenEqualsBruteForce) {
  expect_matches_brute_force({Cloud(1500, Eigen::Vector3f(1.0F, -2.0F, 0.5F)), 30, 50}, 10'000, 19);
}

TEST(OrganisedIndex, GivenOnePoint_When10kQueries_ThenEqualsBruteForce) {
  expect_matches_brute_force({Cloud{Eigen::Vector3f(3.0F, 4.0F, 0.0F)}, 1, 1}, 10'000, 20);
}

TEST(OrganisedIndex, GivenEmptyScan_WhenQueried_ThenNothingFound) {
  OrganisedIndex index;
  ASSERT_TRUE(index.init(1024, 16));
  const Cloud empty;
  ASSERT_TRUE(index.rebuild(empty, 16, 0));
  Neighbour n;
  EXPECT_FALSE(index.nearest({0, 0, 0}, n));
  EXPECT_FALSE(index.any_within({0, 0, 0}, 100.0F));
  EXPECT_TRUE(index.empty());
  expect_matches_brute_force({Cloud{}, 1, 0}, 1000, 21);
}

TEST(OrganisedIndex, GivenNonFinitePoints_WhenRebuilt_ThenRejectedAndCounted) {
  Organised c = uniform_cloud(1024, 16, 8);
  const float inf = std::numeric_limits<float>::infinity();
  c.points[0] = {kNaN, 0, 0};
  c.points[5] = {0, inf, 0};
  c.points[77] = {-inf, -inf, kNaN};
  c.points[1023] = {0, 0, kNaN};
  OrganisedIndex index;
  ASSERT_TRUE(index.init(1024, 16));
  ASSERT_TRUE(index.rebuild(c.points, 16, 64));
  EXPECT_EQ(index.rejected_points(), 4U);
  EXPECT_EQ(index.size(), 1020U);
  // A query right at a rejected point's finite coordinates never returns it.
  Neighbour n;
  ASSERT_TRUE(index.nearest({0, 0, 0}, n));
  EXPECT_TRUE(c.points[n.index].allFinite());
  expect_matches_brute_force(c, 10'000, 22);
}

TEST(OrganisedIndex, GivenAllPointsNaN_WhenQueried_ThenNothingFound) {
  OrganisedIndex index;
  ASSERT_TRUE(index.init(256, 4));
  const Cloud nan_cloud(256, Eigen::Vector3f::Constant(kNaN));
  ASSERT_TRUE(index.rebuild(nan_cloud, 4, 64));
  Neighbour n;
  EXPECT_FALSE(index.nearest({0, 0, 0}, n));
  EXPECT_FALSE(index.any_within({0, 0, 0}, 1e3F));
  EXPECT_EQ(index.rejected_points(), 256U);
}

TEST(OrganisedIndex, GivenLayoutBeyondCapacity_WhenRebuilt_ThenRefusedAndEmpty) {
  OrganisedIndex index;
  ASSERT_TRUE(index.init(1000, 16));
  const Organised ok = uniform_cloud(960, 16, 9);
  ASSERT_TRUE(index.rebuild(ok.points, 16, 60));
  const Organised big = uniform_cloud(1024, 16, 9);
  EXPECT_FALSE(index.rebuild(big.points, 16, 64));  // more points than capacity
  EXPECT_TRUE(index.empty());
  EXPECT_FALSE(index.rebuild(ok.points, 32, 30));  // more rings than configured
  EXPECT_FALSE(index.rebuild(ok.points, 16, 59));  // size does not match rings x columns
  EXPECT_EQ(index.refused_rebuilds(), 3U);
  Neighbour n;
  EXPECT_FALSE(index.nearest({0, 0, 0}, n));
  // Every layout up to the capacity fits, however it is shaped.
  for (std::uint32_t rings = 1; rings <= 16; ++rings) {
    const std::uint32_t cols = 1000 / rings;
    const Cloud c(std::size_t{rings} * cols, Eigen::Vector3f(1, 2, 3));
    EXPECT_TRUE(index.rebuild(c, rings, cols)) << rings << " x " << cols;
  }
}

TEST(OrganisedIndex, GivenUninitialisedIndex_WhenRebuilt_ThenRefused) {
  OrganisedIndex index;
  const Cloud c(16, Eigen::Vector3f::Zero());
  EXPECT_FALSE(index.rebuild(c, 4, 4));
  EXPECT_FALSE(index.init(0, 4));
}

TEST(OrganisedIndex, GivenNonFiniteQueryOrRadius_WhenQueried_ThenNothingFound) {
  const Organised c = uniform_cloud(256, 4, 10);
  OrganisedIndex index;
  ASSERT_TRUE(index.init(256, 4));
  ASSERT_TRUE(index.rebuild(c.points, 4, 64));
  Neighbour n;
  EXPECT_FALSE(index.nearest({kNaN, 0, 0}, n));
  EXPECT_FALSE(index.any_within({0, 0, 0}, kNaN));
  EXPECT_FALSE(index.any_within({0, 0, 0}, -1.0F));
  EXPECT_FALSE(index.any_within({0, 0, 0}, std::numeric_limits<float>::infinity()));
}

TEST(OrganisedIndex, GivenInitialisedIndex_WhenRebuiltAndQueried_ThenNoAllocationNoPageFault) {
  const Organised a = lidar_cloud(128, 2048, 30);
  const Organised b = lidar_cloud(64, 1024, 31);
  const Cloud qs = saflip::test::make_queries(saflip::test::layout_for_points(65'536), 40, 3);
  OrganisedIndex index;
  ASSERT_TRUE(index.init(128 * 2048, 128));
  float sink = 0.0F;
  auto cycle = [&](const Organised& c) {
    ASSERT_TRUE(index.rebuild(c.points, c.rings, c.columns));
    for (const auto& q : qs) {
      Neighbour n;
      if (index.nearest(q, n)) {
        sink += n.distance_sq_m2;
      }
      sink += index.any_within(q, 2.5F) ? 1.0F : 0.0F;
    }
  };
  cycle(a);  // warm-up: first touch of the node buffer
  cycle(b);
  saflip::test::AllocGuard guard;
  for (int k = 0; k < 5; ++k) {
    cycle(a);
    cycle(b);
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_GT(sink, 0.0F);
}

}  // namespace
