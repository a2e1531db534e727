#pragma once
// The simulated DroneCAN IMU node (DESIGN 7): uavcan.equipment.ahrs.RawIMU transfers and
// NodeStatus at 1 Hz on a hal::CanBus, encoded by the firmware's own DroneCAN codec. One device,
// two transports: `saflip sim run` puts it on sim/run's in-memory CAN bus and feeds it the true
// vehicle motion (sim::SimImu); `saflip can sim-imu` puts it on a SocketCAN interface (through a
// fault injector) and feeds it a motion profile. Readings come in body FLU and go out in FRD, as
// a real FRD device reports them.
//
// Host code: no allocation; O(1) per call. One thread.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/node_status_publisher.hpp"
#include "saflip/hal/can.hpp"

namespace saflip::sim::devices {

/// What the IMU measures at one instant, in body FLU.
struct ImuReading {
  Eigen::Vector3d omega_flu_rad_s = Eigen::Vector3d::Zero();  // angular rate
  Eigen::Vector3d f_flu_m_s2 = Eigen::Vector3d::Zero();       // specific force (a - g)
};

struct DroneCanImuNodeConfig {
  std::uint8_t node_id = 42;
  double rate_hz = 200.0;  // RawIMU rate: the integration interval of each sample is 1 / rate
};

class DroneCanImuNode {
 public:
  /// `t0_ns` starts the NodeStatus uptime. The bus must outlive the node.
  DroneCanImuNode(const DroneCanImuNodeConfig& cfg, hal::CanBus& bus, std::int64_t t0_ns);

  /// Sends NodeStatus (mode operational) when one is due at t_ns. O(1).
  void heartbeat(std::int64_t t_ns);
  /// Sends one RawIMU transfer for a sample taken at t_ns (timestamp_usec = t_ns / 1000), latest
  /// values and integrals over 1 / rate. A frame the bus refuses is counted. O(1).
  void publish(std::int64_t t_ns, const ImuReading& reading);

  [[nodiscard]] const DroneCanImuNodeConfig& config() const { return cfg_; }
  [[nodiscard]] std::uint64_t samples() const { return samples_; }
  [[nodiscard]] std::uint64_t send_failures() const { return send_failures_; }
  [[nodiscard]] std::uint64_t node_status_sent() const { return heartbeat_.sent(); }

 private:
  DroneCanImuNodeConfig cfg_;
  hal::CanBus& bus_;
  drivers::can::dronecan::NodeStatusPublisher heartbeat_;
  std::uint16_t crc_seed_;
  std::uint8_t transfer_id_ = 0;
  std::array<std::uint8_t, drivers::can::dronecan::RawImu::kMaxBytes> payload_{};
  std::array<hal::CanFrame, 24> frames_{};
  std::uint64_t samples_ = 0;
  std::uint64_t send_failures_ = 0;
};

}  // namespace saflip::sim::devices
