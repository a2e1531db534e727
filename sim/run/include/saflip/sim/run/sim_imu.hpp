#pragma once
// The simulator's IMU: the shared DroneCAN IMU node (sim/devices) fed with the true vehicle
// motion, on the bus `saflip sim run` gives it (its in-memory CAN bus). Specific force is the
// acceleration minus gravity, the rate is the yaw rate; body axes follow yaw only.
//
// Host code: no allocation; O(1) per sample. One thread.

#include <cstdint>

#include "saflip/hal/can.hpp"
#include "saflip/sim/devices/dronecan_imu_node.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"

namespace saflip::sim {

using SimImuConfig = devices::DroneCanImuNodeConfig;

class SimImu {
 public:
  SimImu(const SimImuConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns);
  /// Publishes every sample due up to t_ns from the vehicle's current state. O(samples).
  void advance(std::int64_t t_ns, const VehicleState& state);
  [[nodiscard]] std::uint64_t samples() const { return node_.samples(); }
  [[nodiscard]] std::uint64_t send_failures() const { return node_.send_failures(); }

  /// What an IMU on this vehicle measures (body FLU).
  static devices::ImuReading reading(const VehicleState& state);

 private:
  devices::DroneCanImuNode node_;
  std::int64_t period_ns_;
  std::int64_t next_ns_;
};

}  // namespace saflip::sim
