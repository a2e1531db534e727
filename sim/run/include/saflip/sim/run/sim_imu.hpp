#pragma once
// The simulated DroneCAN IMU node (DESIGN 7): publishes uavcan.equipment.ahrs.RawIMU at a fixed
// rate and NodeStatus at 1 Hz on a CAN bus, through the firmware's own DroneCAN codec. Its
// readings come from the true vehicle motion: specific force (acceleration minus gravity) and
// yaw rate in the body frame, converted FLU -> FRD as a real FRD device reports them.
//
// Host code: no allocation; O(1) per sample. One thread.

#include <array>
#include <cstdint>

#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/node_status_publisher.hpp"
#include "saflip/hal/can.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"

namespace saflip::sim {

struct SimImuConfig {
  std::uint8_t node_id = 42;
  double rate_hz = 200.0;
};

class SimImu {
 public:
  SimImu(const SimImuConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns);
  /// Publishes every sample due up to t_ns from the vehicle's current state. O(samples).
  void advance(std::int64_t t_ns, const VehicleState& state);
  [[nodiscard]] std::uint64_t samples() const { return samples_; }
  [[nodiscard]] std::uint64_t send_failures() const { return send_failures_; }

 private:
  SimImuConfig cfg_;
  hal::CanBus& bus_;
  drivers::can::dronecan::NodeStatusPublisher heartbeat_;
  std::uint16_t crc_seed_;
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::uint8_t transfer_id_ = 0;
  std::array<std::uint8_t, drivers::can::dronecan::RawImu::kMaxBytes> payload_{};
  std::array<hal::CanFrame, 24> frames_{};
  std::uint64_t samples_ = 0;
  std::uint64_t send_failures_ = 0;
};

}  // namespace saflip::sim
