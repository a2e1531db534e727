// BM_Index/<impl>/<points>/<queries>: one scan's index rebuild plus its queries, the per-scan
// pattern of the planner (DESIGN 4.6, 9). saflip's organised index runs beside the baselines a
// user would otherwise pick (nanoflann rebuilt per scan, leaf 10 and 20) and brute force, in the
// same process, so their ratio holds on a noisy machine.
#include <benchmark/benchmark.h>

#include "cloud_adaptor.hpp"

#include <map>
#include <nanoflann.hpp>
#include <string>
#include <vector>

#include "saflip/core/spatial_index.hpp"
#include "saflip/test/synthetic_scan.hpp"

namespace {

using saflip::bench::Cloud;

struct Scene {
  saflip::test::SyntheticScanConfig cfg;
  Cloud organised;  // rings x columns, NaN for no return
  Cloud finite;     // the same points without NaN: what a KD-tree user feeds nanoflann
  Cloud queries;
};

const Scene& scene(std::uint32_t points, std::uint32_t queries) {
  static std::map<std::pair<std::uint32_t, std::uint32_t>, Scene> cache;
  auto [it, inserted] = cache.try_emplace({points, queries});
  if (inserted) {
    Scene& s = it->second;
    s.cfg = saflip::test::layout_for_points(points);
    s.organised = saflip::test::make_lidar_scan(s.cfg);
    for (const auto& p : s.organised) {
      if (p.allFinite()) {
        s.finite.push_back(p);
      }
    }
    s.queries = saflip::test::make_queries(s.cfg, queries, 5);
  }
  return it->second;
}

void bm_saflip(benchmark::State& state, std::uint32_t points, std::uint32_t queries) {
  const Scene& s = scene(points, queries);
  saflip::core::OrganisedIndex index;
  index.init(points, s.cfg.rings);
  for (auto _ : state) {
    index.rebuild(s.organised, s.cfg.rings, s.cfg.columns);
    for (const auto& q : s.queries) {
      saflip::core::Neighbour n;
      index.nearest(q, n);
      benchmark::DoNotOptimize(n);
    }
  }
  state.counters["points"] = static_cast<double>(points);
}

using saflip::bench::CloudAdaptor;
using saflip::bench::KdTree;

void bm_nanoflann(benchmark::State& state, std::uint32_t points, std::uint32_t queries, std::size_t leaf) {
  const Scene& s = scene(points, queries);
  const CloudAdaptor adaptor{&s.finite};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf));
  for (auto _ : state) {
    tree.buildIndex();  // per scan, as a user of nanoflann rebuilds it
    for (const auto& q : s.queries) {
      std::uint32_t idx = 0;
      float d2 = 0.0F;
      nanoflann::KNNResultSet<float, std::uint32_t> result(1);
      result.init(&idx, &d2);
      tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
      benchmark::DoNotOptimize(idx);
    }
  }
  state.counters["points"] = static_cast<double>(points);
}

void bm_brute(benchmark::State& state, std::uint32_t points, std::uint32_t queries) {
  const Scene& s = scene(points, queries);
  for (auto _ : state) {
    for (const auto& q : s.queries) {
      saflip::core::Neighbour n;
      saflip::core::brute_force_nearest(s.organised, q, n);
      benchmark::DoNotOptimize(n);
    }
  }
  state.counters["points"] = static_cast<double>(points);
}

const bool g_registered = [] {
  for (const std::uint32_t points : {28'800U, 65'536U, 131'072U, 262'144U}) {
    for (const std::uint32_t queries : {10U, 40U}) {
      const std::string suffix = "/" + std::to_string(points) + "/" + std::to_string(queries);
      benchmark::RegisterBenchmark(("BM_Index/saflip" + suffix).c_str(), bm_saflip, points, queries)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_Index/nanoflann10" + suffix).c_str(), bm_nanoflann, points, queries,
                                   std::size_t{10})
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_Index/nanoflann20" + suffix).c_str(), bm_nanoflann, points, queries,
                                   std::size_t{20})
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_Index/brute" + suffix).c_str(), bm_brute, points, queries)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
