// BM_PlannerCycle/<points>/<N>: one whole planner cycle on an organised LiDAR-like scan (DESIGN 9):
// transform + surface-of-interest filter, the organised index over the surface and over every point,
// the horizon of N steps, the mission update and safety on every reference.
// BM_PlannerCycleNanoflann/<points>/<N>: the same core code (same filter, same mission and safety
// calls) with nanoflann KD-trees (leaf 20, the faster of the two leaf sizes in
// ../shared/notes/spatial-index.md) rebuilt over the compacted surface and scan points.
// Both run in the same process so their ratio holds on a noisy machine.
#include <benchmark/benchmark.h>

#include "cloud_adaptor.hpp"

#include <map>
#include <memory>
#include <nanoflann.hpp>
#include <string>
#include <vector>

#include "saflip/core/planner.hpp"
#include "saflip/test/synthetic_scan.hpp"

namespace {

using saflip::bench::Cloud;
using saflip::core::MissionInput;
using saflip::core::ViewPose;

struct Scan {
  saflip::test::SyntheticScanConfig cfg;
  Cloud points;  // sensor frame, rings x columns, NaN = no return
};

const Scan& scan_of(std::uint32_t points) {
  static std::map<std::uint32_t, Scan> cache;
  auto [it, inserted] = cache.try_emplace(points);
  if (inserted) {
    it->second.cfg = saflip::test::layout_for_points(points);
    it->second.points = saflip::test::make_lidar_scan(it->second.cfg);
  }
  return it->second;
}

// The synthetic scene has its wall 7 m from the sensor and the ground 2 m below, so the planner is
// scaled down from the paper's 20 m: d_view 4 m, clearance 1 m, the ground below the band.
saflip::core::PlannerParams params_for(std::uint32_t horizon) {
  saflip::core::PlannerParams p;
  p.view.d_view_m = 4.0;
  p.view.horizon = horizon;
  p.filter.ground_band_m = 1.0;
  p.safety.clearance_min_m = 1.0;
  p.safety.step_max_m = 10.0;
  return p;
}

saflip::core::MissionRoute route() {
  saflip::core::MissionRoute r;
  // 4 m along the wall: the horizon sweeps to it in a few steps and holds there for the rest, so
  // every horizon stays on the part of the wall inside the view cone (d_view 4 m shows |y| < 5.8 m).
  r.add(Eigen::Vector3d(7.0, 4.0, 0.0));
  return r;
}

const ViewPose kVehicle{Eigen::Vector3d::Zero(), 0.0};
MissionInput input() {
  return MissionInput{1, kVehicle, saflip::core::SensorTimes{1, 1, 1}};
}

bool check_full_horizon(benchmark::State& state, const saflip::core::MissionOutput& out, std::uint32_t n) {
  if (out.state != saflip::core::MissionState::kTransit || out.reference_count != n || !out.verdict.accepted()) {
    state.SkipWithError("the benchmark scene did not give a full accepted horizon");
    return false;
  }
  return true;
}

// After the timed cycles: they swept (the cone reached ahead) and still planned the full horizon.
void check_swept(benchmark::State& state, const saflip::core::Mission& mission, const saflip::core::MissionOutput& next,
                 std::uint32_t n) {
  if (mission.travel_side() == 0) {
    state.SkipWithError("the benchmark did not plan sweeping cycles");
    return;
  }
  check_full_horizon(state, next, n);
}

void bm_planner_cycle(benchmark::State& state, std::uint32_t points, std::uint32_t horizon) {
  const Scan& s = scan_of(points);
  auto planner = std::make_unique<saflip::core::Planner>();
  if (!planner->init(params_for(horizon), route(), points, s.cfg.rings)) {
    state.SkipWithError("planner init failed");
    return;
  }
  const saflip::core::ScanView scan{s.points, s.cfg.rings, s.cfg.columns, saflip::core::Transform::Identity()};
  planner->mission().start(0, kVehicle);
  if (!check_full_horizon(state, planner->cycle(scan, input()), horizon)) {
    return;
  }
  // No reset between cycles: the first one set the sweep's direction, so the filter's cone reaches
  // ahead as it does in every sweeping cycle (and the vehicle stays put, so every cycle plans the
  // same horizon).
  for (auto _ : state) {
    planner->mission().events().clear();
    const saflip::core::MissionOutput& out = planner->cycle(scan, input());
    benchmark::DoNotOptimize(out.reference);
  }
  check_swept(state, planner->mission(), planner->cycle(scan, input()), horizon);
  state.counters["points"] = static_cast<double>(points);
  state.counters["N"] = static_cast<double>(horizon);
}

// --- the nanoflann pipeline -----------------------------------------------------------------------

using saflip::bench::CloudAdaptor;
using saflip::bench::KdTree;

// nanoflann behind the planner's interface; any_within is the exact nearest within the radius, as
// radiusSearch would allocate its result vector.
class NanoflannSource final : public saflip::core::NearestSource {
 public:
  NanoflannSource(const KdTree& tree, const Cloud& pts) : tree_(&tree), pts_(&pts) {}
  bool nearest(const Eigen::Vector3f& q, Eigen::Vector3f& p) const override {
    float d2 = 0.0F;
    std::uint32_t i = 0;
    if (!knn(q, i, d2)) {
      return false;
    }
    p = (*pts_)[i];
    return true;
  }
  [[nodiscard]] bool any_within(const Eigen::Vector3f& q, float r) const override {
    float d2 = 0.0F;
    std::uint32_t i = 0;
    return knn(q, i, d2) && d2 <= r * r;
  }

 private:
  bool knn(const Eigen::Vector3f& q, std::uint32_t& i, float& d2) const {
    if (pts_->empty()) {
      return false;
    }
    nanoflann::KNNResultSet<float, std::uint32_t> result(1);
    result.init(&i, &d2);
    tree_->findNeighbors(result, q.data(), nanoflann::SearchParams());
    return true;
  }
  const KdTree* tree_;
  const Cloud* pts_;
};

void compact(std::span<const Eigen::Vector3f> in, Cloud& out) {
  out.clear();  // capacity reserved at set-up: no allocation here
  for (const Eigen::Vector3f& p : in) {
    if (p.allFinite()) {
      out.push_back(p);
    }
  }
}

void bm_planner_cycle_nanoflann(benchmark::State& state, std::uint32_t points, std::uint32_t horizon) {
  const Scan& s = scan_of(points);
  const saflip::core::PlannerParams params = params_for(horizon);
  saflip::core::ScanProcessor processor;
  auto mission = std::make_unique<saflip::core::Mission>();
  if (!processor.init(points) || !mission->init(route(), params)) {
    state.SkipWithError("init failed");
    return;
  }
  Cloud surface_pts;
  Cloud all_pts;
  surface_pts.reserve(points);
  all_pts.reserve(points);
  // nanoflann keeps a reference to the adaptor: they must outlive the trees.
  const CloudAdaptor surface_adaptor{&surface_pts};
  const CloudAdaptor all_adaptor{&all_pts};
  KdTree surface_tree(3, surface_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(20));
  KdTree all_tree(3, all_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(20));
  const NanoflannSource surface(surface_tree, surface_pts);
  const NanoflannSource all_sensor(all_tree, all_pts);
  const saflip::core::SensorFrameSource all(all_sensor, saflip::core::Transform::Identity());
  auto cycle = [&]() -> const saflip::core::MissionOutput& {
    processor.process(s.points, s.cfg.rings, s.cfg.columns, saflip::core::Transform::Identity(), kVehicle, params.view,
                      params.filter, mission->travel_side());
    compact(processor.surface_map(), surface_pts);
    compact(s.points, all_pts);  // every point, sensor frame (as the planner does)
    surface_tree.buildIndex();
    all_tree.buildIndex();
    return mission->update(input(), surface, all);
  };
  mission->start(0, kVehicle);
  if (!check_full_horizon(state, cycle(), horizon)) {
    return;
  }
  for (auto _ : state) {  // as above: no reset, the cone reaching ahead
    mission->events().clear();
    const saflip::core::MissionOutput& out = cycle();
    benchmark::DoNotOptimize(out.reference);
  }
  check_swept(state, *mission, cycle(), horizon);
  state.counters["points"] = static_cast<double>(points);
  state.counters["N"] = static_cast<double>(horizon);
}

const bool g_registered = [] {
  for (const std::uint32_t points : {28'800U, 65'536U, 262'144U}) {
    for (const std::uint32_t n : {5U, 20U, 50U}) {
      const std::string suffix = "/" + std::to_string(points) + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(("BM_PlannerCycle" + suffix).c_str(), bm_planner_cycle, points, n)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_PlannerCycleNanoflann" + suffix).c_str(), bm_planner_cycle_nanoflann, points, n)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace
