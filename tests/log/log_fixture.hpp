#pragma once
// A small flight log written the way the simulator writes one, shared by the MCAP tests: known
// message counts per channel, several chunks (tiny chunk size), a scan with no-returns.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "saflip/rt/log/flight_log.hpp"

namespace saflip::rt::log::test {

struct ExpectedCounts {
  int poses = 12, estimates = 12, references = 6, horizons = 6, scans = 2, landmarks = 1, captures = 3, events = 4;
  [[nodiscard]] int total() const {
    return poses + estimates + references + horizons + scans + landmarks + captures + events;
  }
};

inline bool write_sample_flight(const std::string& path, std::string& error, const ExpectedCounts& n = {}) {
  FlightLog log;
  FlightLog::Options options;
  options.chunk_size = 4096;  // several chunks, so chunk and message indexes are exercised
  if (!log.open(path, options, error)) return false;
  constexpr std::int64_t kStep = 100'000'000;  // 10 Hz
  bool ok = log.landmarks(0, std::vector<Eigen::Vector3d>{{0, -20, 10}, {30, -20, 10}, {30, -20, 25}});
  for (int i = 0; i < n.poses; ++i) {
    const core::Pose p{{1.0 * i, -20.0, 10.0}, core::quat_from_yaw(1.5)};
    ok = ok && log.vehicle_pose(i * kStep, p);
    ok = ok && log.pose_estimate(i * kStep + 1, core::Pose{p.p_map_m + Eigen::Vector3d(0.01, 0, 0), p.q_map_base});
  }
  for (int i = 0; i < n.references; ++i) {
    const core::ViewPose ref{{2.0 * i, -20.0, 10.0}, 1.5};
    ok = ok && log.reference(2 * i * kStep, ref);
    std::vector<core::ViewPose> horizon;
    for (int k = 1; k <= 5; ++k)
      horizon.push_back({{2.0 * (i + k), -20.0, 10.0}, 1.5});
    ok = ok && log.horizon(2 * i * kStep, horizon);
  }
  for (int s = 0; s < n.scans; ++s) {
    std::vector<Eigen::Vector3f> pts;
    for (int k = 0; k < 100; ++k)
      pts.emplace_back(static_cast<float>(k) * 0.1F, 0.0F, 5.0F);
    pts.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F);  // a no-return
    ok = ok && log.scan(s * 5 * kStep, pts);
  }
  for (int c = 0; c < n.captures; ++c) {
    ok = ok && log.capture(3 * c * kStep, static_cast<std::uint32_t>(c), {{3.0 * c, -20.0, 10.0}, 1.5}, {0, 1, 0, 1});
  }
  const char* states[] = {"IDLE", "TRANSIT", "INSPECT", "RETURN", "DONE"};
  for (int e = 0; e < n.events; ++e)
    ok = ok && log.event(e * 3 * kStep, states[e], states[e + 1], "test");
  if (!ok) {
    error = "a log call failed";
    return false;
  }
  return log.close(error);
}

}  // namespace saflip::rt::log::test
