#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace saflip::test {
namespace {

std::uint32_t samples(float a, float b, float step) {
  return static_cast<std::uint32_t>(std::lround((b - a) / step)) + 1U;
}

template <typename F>
Scene grid(float c0, float c1, float r0, float r1, float step, F make) {
  Scene s;
  s.columns = samples(c0, c1, step);
  s.rings = samples(r0, r1, step);
  s.points.reserve(std::size_t{s.columns} * s.rings);
  for (std::uint32_t c = 0; c < s.columns; ++c) {
    for (std::uint32_t r = 0; r < s.rings; ++r) {
      s.points.push_back(make(c0 + step * static_cast<float>(c), r0 + step * static_cast<float>(r)));
    }
  }
  return s;
}

}  // namespace

Scene plane_x(float x, float y0, float y1, float z0, float z1, float step_m) {
  return grid(y0, y1, z0, z1, step_m, [x](float y, float z) { return Eigen::Vector3f(x, y, z); });
}
Scene plane_y(float y, float x0, float x1, float z0, float z1, float step_m) {
  return grid(x0, x1, z0, z1, step_m, [y](float x, float z) { return Eigen::Vector3f(x, y, z); });
}
Scene plane_z(float z, float x0, float x1, float y0, float y1, float step_m) {
  return grid(x0, x1, y0, y1, step_m, [z](float x, float y) { return Eigen::Vector3f(x, y, z); });
}
Scene pole(float x, float y, float z0, float z1, float step_m) {
  return grid(0.0F, 0.0F, z0, z1, step_m, [x, y](float, float z) { return Eigen::Vector3f(x, y, z); });
}

Scene single_point(const Eigen::Vector3f& p) {
  Scene s;
  s.points = {p};
  s.rings = 1;
  s.columns = 1;
  return s;
}

Scene no_return() {
  return single_point(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
}

Scene leaning_x(double x0, double angle_deg, double y0, double y1, double z0, double z1, double step_m) {
  Scene s;
  const double cot = 1.0 / std::tan(angle_deg * std::numbers::pi / 180.0);
  for (double y = y0; y <= y1 + 1e-9; y += step_m) {
    std::uint32_t rings = 0;
    for (double z = z0; z <= z1 + 1e-9; z += step_m) {
      s.points.emplace_back(static_cast<float>(x0 + z * cot), static_cast<float>(y), static_cast<float>(z));
      ++rings;
    }
    s.rings = rings;
    ++s.columns;
  }
  return s;
}

Scene two_bench_faces() {
  return join(
      join(plane_x(20.0F, -30.0F, 70.0F, -10.0F, 12.0F, 0.5F), plane_z(12.0F, 20.5F, 27.5F, -30.0F, 70.0F, 0.5F)),
      plane_x(28.0F, -30.0F, 70.0F, 12.0F, 30.0F, 0.5F));
}

Scene join(const Scene& a, const Scene& b) {
  Scene s;
  s.rings = std::max(a.rings, b.rings);
  s.columns = a.columns + b.columns;
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (const Scene* part : {&a, &b}) {
    for (std::uint32_t c = 0; c < part->columns; ++c) {
      for (std::uint32_t r = 0; r < s.rings; ++r) {
        s.points.push_back(r < part->rings ? part->points[std::size_t{c} * part->rings + r] : nan);
      }
    }
  }
  return s;
}

IndexedScene::IndexedScene(Scene scene) : scene_(std::move(scene)), source_(index_, scene_.points) {
  index_.init(static_cast<std::uint32_t>(scene_.points.size()), std::max(scene_.rings, 1U));
  index_.rebuild(scene_.points, scene_.rings, scene_.columns);
}

Eigen::Vector3d brute_nearest(const Scene& s, const Eigen::Vector3d& q) {
  core::Neighbour n;
  core::brute_force_nearest(s.points, q.cast<float>(), n);
  return s.points[n.index].cast<double>();
}

Flight fly(core::Planner& planner, const Scene& scene, const core::ViewPose& start, int max_cycles,
           const Scene* (*scene_at)(int cycle)) {
  Flight f;
  core::ViewPose vehicle = start;
  f.path.push_back(vehicle);
  planner.mission().start(0, vehicle);
  for (int k = 0; k < max_cycles; ++k) {
    const Scene* s = scene_at != nullptr ? scene_at(k) : &scene;
    core::ScanView scan;
    scan.points_sensor = s->points;
    scan.rings = s->rings;
    scan.columns = s->columns;
    core::MissionInput in;
    in.t_ns = static_cast<std::int64_t>(k) * kCycle_ns;
    in.vehicle = vehicle;
    in.sensors = core::SensorTimes{in.t_ns, in.t_ns, in.t_ns};
    const core::MissionOutput& out = planner.cycle(scan, in);
    f.outputs.push_back(out);
    for (const core::MissionEvent& e : planner.mission().events().events()) {
      f.events.push_back(e);
    }
    planner.mission().events().clear();
    if (out.state == core::MissionState::kInspect && planner.mission().horizon().size > 0) {
      f.inspect_distance_m.push_back(planner.mission().horizon().steps[0].frame.d_m);
    }
    ++f.cycles;
    f.final_state = out.state;
    if (out.state == core::MissionState::kDone || out.state == core::MissionState::kAbort) {
      break;
    }
    if (out.has_reference) {
      vehicle = out.reference;
    }
    f.path.push_back(vehicle);
  }
  return f;
}

int count_events(const Flight& f, core::EventReason r) {
  return static_cast<int>(
      std::count_if(f.events.begin(), f.events.end(), [r](const core::MissionEvent& e) { return e.reason == r; }));
}
int count_events(const Flight& f, core::EventReason r, core::MissionState s) {
  return static_cast<int>(std::count_if(f.events.begin(), f.events.end(),
                                        [r, s](const core::MissionEvent& e) { return e.reason == r && e.state == s; }));
}

}  // namespace saflip::test
