#include "saflip/sim/devices/dronecan_imu_node.hpp"

#include "saflip/core/frames.hpp"
#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/transport.hpp"

namespace saflip::sim::devices {
namespace dc = drivers::can::dronecan;

namespace {
std::array<float, 3> to_f32(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
}  // namespace

DroneCanImuNode::DroneCanImuNode(const DroneCanImuNodeConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns)
    : cfg_(cfg), bus_(bus), heartbeat_(cfg.node_id, t0_ns), crc_seed_(dc::crc_seed(dc::RawImu::kSignature)) {}

void DroneCanImuNode::heartbeat(std::int64_t t_ns) {
  dc::NodeStatus status;
  status.mode = dc::NodeStatus::kModeOperational;
  (void)heartbeat_.poll(t_ns, bus_, status);
}

void DroneCanImuNode::publish(std::int64_t t_ns, const ImuReading& reading) {
  const double dt_s = 1.0 / cfg_.rate_hz;
  const Eigen::Vector3d w_frd = core::flu_to_frd(reading.omega_flu_rad_s);
  const Eigen::Vector3d f_frd = core::flu_to_frd(reading.f_flu_m_s2);
  dc::RawImu m;
  m.timestamp_usec = static_cast<std::uint64_t>(t_ns / 1000);
  m.integration_interval = static_cast<float>(dt_s);
  m.rate_gyro_latest = to_f32(w_frd);
  m.accelerometer_latest = to_f32(f_frd);
  m.rate_gyro_integral = to_f32(w_frd * dt_s);
  m.accelerometer_integral = to_f32(f_frd * dt_s);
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
}

}  // namespace saflip::sim::devices
