// World queries: batched casts equal single casts, nearest points equal brute force, occlusion,
// and the batch path proven allocation-free.
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <vector>

#include "saflip/sim/common/random.hpp"
#include "saflip/sim/common/worker_pool.hpp"
#include "saflip/sim/world/scenes.hpp"
#include "saflip/sim/world/world.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace saflip::sim {
namespace {

std::unique_ptr<World> pit_world() {
  PitWallParams p;
  p.length_m = 80.0;
  p.benches = 2;
  std::string error;
  auto w = World::create(make_pit_wall(p), error);
  EXPECT_NE(w, nullptr) << error;
  return w;
}

std::vector<Ray> scan_rays(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Ray> rays(n);
  for (auto& r : rays) {
    r.origin_m = {static_cast<float>(rng.uniform(-20, 20)), -15.0F, static_cast<float>(rng.uniform(2, 20))};
    // Some rays point up and away: they must miss.
    r.direction = Eigen::Vector3f(static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1)),
                                  static_cast<float>(rng.uniform(-1, 1)))
                      .normalized();
    r.t_max = 200.0F;
  }
  return rays;
}

TEST(WorldQueries, GivenABatchOfRaysWhenCastTogetherThenEachHitEqualsTheSingleCast) {
  const auto w = pit_world();
  const auto rays = scan_rays(1000, 3);
  std::vector<RayHit> hits(rays.size());
  ASSERT_TRUE(w->cast_batch(rays, hits));
  int n_hit = 0;
  int n_miss = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit single = w->cast(rays[i]);
    ASSERT_EQ(single.hit(), hits[i].hit()) << i;
    if (single.hit()) {
      ++n_hit;
      EXPECT_NEAR(single.distance, hits[i].distance, 1e-4F) << i;
      EXPECT_EQ(single.triangle, hits[i].triangle) << i;
    } else {
      ++n_miss;
    }
  }
  EXPECT_GT(n_hit, 100);
  EXPECT_GT(n_miss, 50);
}

TEST(WorldQueries, GivenABatchSplitOverThreadsThenTheHitsEqualTheSingleThreadedBatch) {
  const auto w = pit_world();
  const auto rays = scan_rays(10'007, 9);  // not a multiple of the packet size
  std::vector<RayHit> one(rays.size()), three(rays.size());
  ASSERT_TRUE(w->cast_batch(rays, one));
  ASSERT_TRUE(w->cast_batch_parallel(rays, three, 3));
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(one[i].distance, three[i].distance) << i;
    ASSERT_EQ(one[i].triangle, three[i].triangle) << i;
  }
  std::vector<RayHit> short_hits(rays.size() - 1);
  EXPECT_FALSE(w->cast_batch_parallel(rays, short_hits, 2));
}

// WorkerPool (sim/common), as the simulated LiDAR uses it: shares of whole grains, each item once.
TEST(WorkerPool, GivenRangesOfEverySizeWhenRunThenEachItemIsDoneOnceInWholeGrains) {
  saflip::sim::WorkerPool pool(3);
  EXPECT_EQ(pool.threads(), 3U);
  struct Seen {
    std::vector<int> count;
    std::size_t grain;
    bool whole_grains = true;
  };
  for (const std::size_t items : {0U, 1U, 15U, 16U, 17U, 100U, 1001U}) {
    for (const std::size_t grain : {1U, 16U}) {
      Seen seen{std::vector<int>(items, 0), grain};
      pool.run(
          items, grain,
          [](void* ctx, std::size_t begin, std::size_t end) {
            auto& s = *static_cast<Seen*>(ctx);
            s.whole_grains = s.whole_grains && (begin % s.grain == 0) && (end % s.grain == 0 || end == s.count.size());
            for (std::size_t i = begin; i < end; ++i) {
              ++s.count[i];  // shares are disjoint: no two threads touch one item
            }
          },
          &seen);
      EXPECT_TRUE(seen.whole_grains) << items << " " << grain;
      for (std::size_t i = 0; i < items; ++i) {
        ASSERT_EQ(seen.count[i], 1) << items << " " << grain << " " << i;
      }
    }
  }
}

struct PooledCast {
  const World* world;
  std::span<const Ray> rays;
  std::span<RayHit> hits;
};

void cast_share(void* ctx, std::size_t begin, std::size_t end) {
  const auto& c = *static_cast<const PooledCast*>(ctx);
  c.world->cast_batch(c.rays.subspan(begin, end - begin), c.hits.subspan(begin, end - begin));
}

TEST(WorkerPool, GivenARayBatchSplitInPacketsWhenCastOnThePoolThenTheHitsEqualTheSingleThreadedBatch) {
  const auto w = pit_world();
  saflip::sim::WorkerPool pool(3);
  const auto rays = scan_rays(5'779, 1);
  std::vector<RayHit> one(rays.size()), pooled(rays.size());
  ASSERT_TRUE(w->cast_batch(rays, one));
  PooledCast c{w.get(), rays, pooled};
  pool.run(rays.size(), 16, &cast_share, &c);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(one[i].distance, pooled[i].distance) << i;
    ASSERT_EQ(one[i].triangle, pooled[i].triangle) << i;
  }
}

TEST(WorkerPool, GivenAStartedPoolWhenRunThenTheCallerAllocatesNothing) {
  const auto w = pit_world();
  saflip::sim::WorkerPool pool(2);
  const auto rays = scan_rays(4096, 1);
  std::vector<RayHit> hits(rays.size());
  PooledCast c{w.get(), rays, hits};
  pool.run(rays.size(), 16, &cast_share, &c);  // warm-up: first touch of Embree's per-thread state
  saflip::test::AllocGuard guard;
  pool.run(rays.size(), 16, &cast_share, &c);
  const saflip::test::AllocStats stats = guard.stop();
  EXPECT_EQ(stats.allocations, 0U);
}

TEST(WorldQueries, GivenMismatchedSpansWhenCastInABatchThenItIsRefused) {
  const auto w = pit_world();
  const auto rays = scan_rays(4, 1);
  std::vector<RayHit> hits(3);
  EXPECT_FALSE(w->cast_batch(rays, hits));
}

TEST(WorldQueries, GivenAWarmWorldWhenAScanIsCastThenNothingIsAllocated) {
  const auto w = pit_world();
  const auto rays = scan_rays(600, 5);
  std::vector<RayHit> hits(rays.size());
  ASSERT_TRUE(w->cast_batch(rays, hits));  // warm-up
  SurfacePoint sp;
  ASSERT_TRUE(w->nearest({0, -10, 5}, 100.0, sp));
  saflip::test::AllocGuard guard;
  const bool ok = w->cast_batch(rays, hits);
  const bool found = w->nearest({1, -10, 5}, 100.0, sp);
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_TRUE(ok);
  EXPECT_TRUE(found);
}

TEST(WorldQueries, GivenRandomPointsWhenTheNearestSurfacePointIsAskedThenItEqualsBruteForce) {
  const auto w = pit_world();
  const TriangleMesh& m = w->mesh();
  Rng rng(11);
  for (int k = 0; k < 25; ++k) {
    const Eigen::Vector3d p(rng.uniform(-30, 30), rng.uniform(-30, 10), rng.uniform(0, 30));
    double best = 1e30;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d c = closest_point_on_triangle(
          p, m.vertices_m[t[0]].cast<double>(), m.vertices_m[t[1]].cast<double>(), m.vertices_m[t[2]].cast<double>());
      best = std::min(best, (c - p).norm());
    }
    SurfacePoint sp;
    ASSERT_TRUE(w->nearest(p, 1000.0, sp));
    EXPECT_NEAR(sp.distance_m, best, 1e-6) << k;
    EXPECT_NEAR((sp.p_map_m - p).norm(), sp.distance_m, 1e-9);
  }
}

TEST(WorldQueries, GivenAPointFarFromEverythingWhenTheSearchRadiusIsShortThenNoPointIsFound) {
  PlaneWallParams p;
  std::string error;
  const auto w = World::create(make_plane_wall(p), error);
  ASSERT_NE(w, nullptr) << error;
  SurfacePoint sp;
  EXPECT_FALSE(w->nearest({5.0, -20.0, 30.0}, 10.0, sp));
  ASSERT_TRUE(w->nearest({5.0, -20.0, 30.0}, 100.0, sp));
  EXPECT_NEAR(sp.distance_m, 20.0, 1e-6);
  EXPECT_NEAR(sp.p_map_m.x(), 5.0, 1e-6);
}

TEST(ClosestPoint, GivenRandomTrianglesThenNoSampledPointOfTheTriangleIsCloser) {
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    auto rnd = [&] { return Eigen::Vector3d(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)); };
    const Eigen::Vector3d a = rnd(), b = rnd(), c = rnd(), p = rnd();
    const Eigen::Vector3d q = closest_point_on_triangle(p, a, b, c);
    const double dq = (q - p).norm();
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; i + j <= 20; ++j) {
        const Eigen::Vector3d s = a + (b - a) * (i / 20.0) + (c - a) * (j / 20.0);
        ASSERT_LE(dq, (s - p).norm() + 1e-12) << k;
      }
    }
    // q lies on the triangle: its barycentric coordinates are in [0, 1].
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_NEAR(n.normalized().dot(q - a), 0.0, 1e-9);
  }
}

TEST(WorldQueries, GivenAWallBetweenTwoPointsThenTheSegmentIsOccludedAndBeforeItIsNot) {
  std::string error;
  const auto w = World::create(make_plane_wall(PlaneWallParams{}), error);
  ASSERT_NE(w, nullptr) << error;
  EXPECT_TRUE(w->occluded({0, -10, 10}, {0, 10, 10}));
  EXPECT_FALSE(w->occluded({0, -10, 10}, {0, 0, 10}));  // ends on the wall: the margin keeps it visible
  EXPECT_FALSE(w->occluded({0, -10, 10}, {0, -5, 10}));
}

TEST(WorldQueries, GivenAnInvalidMeshWhenAWorldIsCreatedThenItIsRefusedWithTheReason) {
  TriangleMesh m;
  m.add_vertex({0, 0, 0});
  m.add_triangle(0, 1, 2, SurfaceKind::kFace);
  std::string error;
  EXPECT_EQ(World::create(m, error), nullptr);
  EXPECT_NE(error.find("vertex 1"), std::string::npos) << error;
  error.clear();
  EXPECT_EQ(World::create(TriangleMesh{}, error), nullptr);
  EXPECT_NE(error.find("no triangles"), std::string::npos) << error;
}

}  // namespace
}  // namespace saflip::sim
