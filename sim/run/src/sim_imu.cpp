#include "saflip/sim/run/sim_imu.hpp"

#include <cmath>

namespace saflip::sim {

namespace {
constexpr double kGravityMps2 = 9.80665;
}  // namespace

SimImu::SimImu(const SimImuConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns)
    : node_(cfg, bus, t0_ns), period_ns_(static_cast<std::int64_t>(1e9 / cfg.rate_hz)), next_ns_(t0_ns) {}

devices::ImuReading SimImu::reading(const VehicleState& state) {
  // Body axes follow yaw only: the planner commands zero roll and pitch (DESIGN 4.1).
  const double c = std::cos(state.yaw_rad);
  const double s = std::sin(state.yaw_rad);
  const Eigen::Vector3d f_map = state.a_map_mps2 + Eigen::Vector3d(0.0, 0.0, kGravityMps2);
  devices::ImuReading r;
  r.f_flu_m_s2 = {c * f_map.x() + s * f_map.y(), -s * f_map.x() + c * f_map.y(), f_map.z()};
  r.omega_flu_rad_s = {0.0, 0.0, state.yaw_rate_rps};
  return r;
}

void SimImu::advance(std::int64_t t_ns, const VehicleState& state) {
  node_.heartbeat(t_ns);
  while (next_ns_ <= t_ns) {
    node_.publish(next_ns_, reading(state));
    next_ns_ += period_ns_;
  }
}

}  // namespace saflip::sim
