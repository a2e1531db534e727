#pragma once
// Scenes for planner tests, built in the test: organised grids of points on planes (rings x
// columns, column-major, like a scan), concatenated column-wise, and the ideal vehicle that lands
// exactly on each reference. Allocates (test-only).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "saflip/core/mission.hpp"
#include "saflip/core/nearest_source.hpp"
#include "saflip/core/planner.hpp"
#include "saflip/core/spatial_index.hpp"

namespace saflip::test {

struct Scene {
  std::vector<Eigen::Vector3f> points;  // column-major, rings per column
  std::uint32_t rings = 0;
  std::uint32_t columns = 0;
};

/// Plane x = const: columns along y (y0..y1), rings along z (z0..z1), spacing `step_m`.
Scene plane_x(float x, float y0, float y1, float z0, float z1, float step_m);
/// Plane y = const: columns along x, rings along z.
Scene plane_y(float y, float x0, float x1, float z0, float z1, float step_m);
/// Plane z = const: columns along x, rings along y.
Scene plane_z(float z, float x0, float x1, float y0, float y1, float step_m);
/// One vertical column of points at (x, y), z0..z1.
Scene pole(float x, float y, float z0, float z1, float step_m);
/// A 1 x 1 scan holding one point (NaN: a scan with no return at all).
Scene single_point(const Eigen::Vector3f& p);
Scene no_return();
/// Columns of b appended to a; the shorter columns are padded with NaN (no return).
Scene join(const Scene& a, const Scene& b);
/// A face leaning back at `angle_deg` from the horizontal, x = x0 + z cot(angle): columns along y
/// (y0..y1), rings up the slope (z0..z1), spacing `step_m` in y and z.
Scene leaning_x(double x0, double angle_deg, double y0, double y1, double z0, double z1, double step_m);
/// A bench seen from x < 0: a face x = 20 up to its crest at z = 12, an 8 m berm (z = 12,
/// x 20.5..27.5), the upper face x = 28 from 12 to 30 m; y from -30 to 70, 0.5 m grid.
Scene two_bench_faces();

/// A scene with its index, ready to answer as a NearestSource.
class IndexedScene {
 public:
  explicit IndexedScene(Scene scene);
  [[nodiscard]] const core::NearestSource& source() const { return source_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }

 private:
  Scene scene_;
  core::OrganisedIndex index_;
  core::OrganisedSource source_;
};

/// Brute-force nearest point (independent of the index) for checks.
Eigen::Vector3d brute_nearest(const Scene& s, const Eigen::Vector3d& q);

/// What an ideal-vehicle run saw.
struct Flight {
  std::vector<core::MissionEvent> events;
  std::vector<core::ViewPose> path;          // vehicle pose at each cycle, start included
  std::vector<double> inspect_distance_m;    // d at the vehicle, every INSPECT cycle that flew
  std::vector<core::MissionOutput> outputs;  // every cycle's output
  core::MissionState final_state = core::MissionState::kIdle;
  int cycles = 0;
};

constexpr std::int64_t kCycle_ns = 100'000'000;  // 10 Hz scans

/// Runs `planner` (already init'ed) from `start` (mission started at t = 0) on a fixed scene in
/// map (T_map_sensor = identity) until DONE, ABORT or max_cycles. The vehicle lands on every
/// reference. `scene_at` may swap the scene by cycle (nullptr: always `scene`).
Flight fly(core::Planner& planner, const Scene& scene, const core::ViewPose& start, int max_cycles,
           const Scene* (*scene_at)(int cycle) = nullptr);

/// Events of one reason (optionally only in one state).
int count_events(const Flight& f, core::EventReason r);
int count_events(const Flight& f, core::EventReason r, core::MissionState s);

}  // namespace saflip::test
