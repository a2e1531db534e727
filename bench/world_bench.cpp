// BM_World*: the simulator's ground-truth costs on the default pit wall (DESIGN 7, 9) - a LiDAR
// scan's rays cast in one batch beside the same rays cast one by one, nearest-surface queries,
// and the per-capture scoring queries. They bound `sim_speedup`; no bar of their own.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/world/scenes.hpp"
#include "saflip/sim/world/world.hpp"

namespace {

using saflip::sim::World;

const World& pit_world() {
  static const auto world = [] {
    std::string error;
    return World::create(saflip::sim::make_pit_wall(saflip::sim::PitWallParams{}), error);
  }();
  return *world;
}

// A spinning LiDAR's rays (rings x columns over 360 deg, +-22.5 deg) from 20 m off the face.
std::vector<saflip::sim::Ray> scan_rays(std::uint32_t rings, std::uint32_t columns) {
  std::vector<saflip::sim::Ray> rays;
  rays.reserve(static_cast<std::size_t>(rings) * columns);
  for (std::uint32_t c = 0; c < columns; ++c) {
    const double az = 2.0 * std::numbers::pi * c / columns;
    for (std::uint32_t r = 0; r < rings; ++r) {
      const double el = (-22.5 + 45.0 * r / (rings - 1)) * std::numbers::pi / 180.0;
      saflip::sim::Ray ray;
      ray.origin_m = {0.0F, -18.0F, 14.0F};
      ray.direction =
          Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                          static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
      ray.t_max = 120.0F;
      rays.push_back(ray);
    }
  }
  return rays;
}

void BM_WorldCastBatch(benchmark::State& state) {
  const World& w = pit_world();
  const auto rays = scan_rays(64, static_cast<std::uint32_t>(state.range(0)) / 64);
  std::vector<saflip::sim::RayHit> hits(rays.size());
  for (auto _ : state) {
    w.cast_batch(rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rays.size()));
}
BENCHMARK(BM_WorldCastBatch)->Arg(65536)->Unit(benchmark::kMillisecond);

void BM_WorldCastBatchParallel(benchmark::State& state) {
  const World& w = pit_world();
  const auto rays = scan_rays(64, static_cast<std::uint32_t>(state.range(0)) / 64);
  std::vector<saflip::sim::RayHit> hits(rays.size());
  for (auto _ : state) {
    w.cast_batch_parallel(rays, hits, static_cast<unsigned>(state.range(1)));
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rays.size()));
}
BENCHMARK(BM_WorldCastBatchParallel)->Args({65536, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WorldCastSingle(benchmark::State& state) {
  const World& w = pit_world();
  const auto rays = scan_rays(64, static_cast<std::uint32_t>(state.range(0)) / 64);
  std::vector<saflip::sim::RayHit> hits(rays.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
      hits[i] = w.cast(rays[i]);
    }
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rays.size()));
}
BENCHMARK(BM_WorldCastSingle)->Arg(65536)->Unit(benchmark::kMillisecond);

void BM_WorldNearest(benchmark::State& state) {
  const World& w = pit_world();
  double x = -50.0;
  for (auto _ : state) {
    saflip::sim::SurfacePoint sp;
    benchmark::DoNotOptimize(w.nearest({x, -18.0, 14.0}, 200.0, sp));
    x = x > 50.0 ? -50.0 : x + 0.37;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WorldNearest);

void BM_TrueViewingDistance(benchmark::State& state) {
  const World& w = pit_world();
  const saflip::sim::CameraModel cam;
  for (auto _ : state) {
    benchmark::DoNotOptimize(saflip::sim::true_viewing_distance(w, cam, {{0.0, -16.0, 14.0}, std::numbers::pi / 2},
                                                                120.0, static_cast<int>(state.range(0))));
  }
}
BENCHMARK(BM_TrueViewingDistance)->Arg(9)->Arg(17)->Unit(benchmark::kMicrosecond);

void BM_ImageOverlap(benchmark::State& state) {
  const World& w = pit_world();
  const saflip::sim::CameraModel cam;
  for (auto _ : state) {
    benchmark::DoNotOptimize(saflip::sim::image_overlap(w, cam, {{0.0, -16.0, 14.0}, std::numbers::pi / 2},
                                                        {{5.5, -16.0, 14.0}, std::numbers::pi / 2}, 120.0, 48, 32));
  }
}
BENCHMARK(BM_ImageOverlap)->Unit(benchmark::kMicrosecond);

}  // namespace
