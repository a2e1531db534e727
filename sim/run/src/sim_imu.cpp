#include "saflip/sim/run/sim_imu.hpp"

#include <cmath>

#include "saflip/core/frames.hpp"
#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/transport.hpp"

namespace saflip::sim {
namespace dc = drivers::can::dronecan;

namespace {
constexpr double kGravityMps2 = 9.80665;

std::array<float, 3> to_f32(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
}  // namespace

SimImu::SimImu(const SimImuConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns)
    : cfg_(cfg),
      bus_(bus),
      heartbeat_(cfg.node_id, t0_ns),
      crc_seed_(dc::crc_seed(dc::RawImu::kSignature)),
      period_ns_(static_cast<std::int64_t>(1e9 / cfg.rate_hz)),
      next_ns_(t0_ns) {}

void SimImu::advance(std::int64_t t_ns, const VehicleState& state) {
  dc::NodeStatus status;
  status.mode = dc::NodeStatus::kModeOperational;
  (void)heartbeat_.poll(t_ns, bus_, status);
  while (next_ns_ <= t_ns) {
    // Body axes follow yaw only: the planner commands zero roll and pitch (DESIGN 4.1).
    const double c = std::cos(state.yaw_rad);
    const double s = std::sin(state.yaw_rad);
    const Eigen::Vector3d f_map = state.a_map_mps2 + Eigen::Vector3d(0.0, 0.0, kGravityMps2);
    const Eigen::Vector3d f_flu(c * f_map.x() + s * f_map.y(), -s * f_map.x() + c * f_map.y(), f_map.z());
    const Eigen::Vector3d w_flu(0.0, 0.0, state.yaw_rate_rps);
    const double dt_s = 1.0 / cfg_.rate_hz;
    dc::RawImu m;
    m.timestamp_usec = static_cast<std::uint64_t>(next_ns_ / 1000);
    m.integration_interval = static_cast<float>(dt_s);
    m.rate_gyro_latest = to_f32(core::flu_to_frd(w_flu));
    m.accelerometer_latest = to_f32(core::flu_to_frd(f_flu));
    m.rate_gyro_integral = to_f32(core::flu_to_frd(w_flu) * dt_s);
    m.accelerometer_integral = to_f32(core::flu_to_frd(f_flu) * dt_s);
    const std::size_t len = dc::encode(m, payload_);
    const std::size_t n = dc::encode_message_transfer({dc::kPriorityHigh, dc::RawImu::kId, cfg_.node_id, transfer_id_},
                                                      crc_seed_, std::span(payload_.data(), len), frames_);
    for (std::size_t i = 0; i < n; ++i) {
      if (bus_.send(frames_[i]) != 1) {
        ++send_failures_;
      }
    }
    transfer_id_ = static_cast<std::uint8_t>((transfer_id_ + 1U) & 0x1FU);
    ++samples_;
    next_ns_ += period_ns_;
  }
}

}  // namespace saflip::sim
