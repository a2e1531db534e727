#pragma once
// The DroneCAN message types saflip speaks, with DSDL serialization for classic CAN (tail array
// optimisation on the last field). Field names are the DSDL names; units are the DSDL's (RawIMU
// and Solution are in the body FRD frame). Encoders return the payload length, 0 when `out` is
// too small or a field is out of range; decoders return false on a payload of the wrong length
// or shape. All: pure, no allocation, O(payload), any thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "saflip/dronecan/reassembler.hpp"

namespace saflip::drivers::can::dronecan {

/// uavcan.protocol.NodeStatus (341).
struct NodeStatus {
  static constexpr std::uint16_t kId = 341;
  static constexpr std::uint64_t kSignature = 0x0F0868D0C1A7C6F1ULL;
  static constexpr std::uint16_t kMaxBytes = 7;
  enum Health : std::uint8_t { kHealthOk = 0, kHealthWarning = 1, kHealthError = 2, kHealthCritical = 3 };
  enum Mode : std::uint8_t {
    kModeOperational = 0,
    kModeInitialization = 1,
    kModeMaintenance = 2,
    kModeSoftwareUpdate = 3,
    kModeOffline = 7
  };

  std::uint32_t uptime_sec = 0;
  std::uint8_t health = kHealthOk;       // uint2
  std::uint8_t mode = kModeOperational;  // uint3
  std::uint8_t sub_mode = 0;             // uint3
  std::uint16_t vendor_specific_status_code = 0;
};

/// uavcan.equipment.ahrs.RawIMU (1003), body FRD.
struct RawImu {
  static constexpr std::uint16_t kId = 1003;
  static constexpr std::uint64_t kSignature = 0x8280632C40E574B5ULL;
  static constexpr std::uint16_t kMaxBytes = 120;
  static constexpr std::size_t kMaxCovariance = 36;

  std::uint64_t timestamp_usec = 0;                // truncated uint56, 0 = unknown
  float integration_interval = 0.0F;               // s; <= 0: integrals unavailable
  std::array<float, 3> rate_gyro_latest{};         // rad/s (float16 on the wire)
  std::array<float, 3> rate_gyro_integral{};       // rad
  std::array<float, 3> accelerometer_latest{};     // m/s^2 (float16 on the wire)
  std::array<float, 3> accelerometer_integral{};   // m/s
  std::array<float, kMaxCovariance> covariance{};  // float16[<=36], tail array
  std::uint8_t covariance_len = 0;
};

/// uavcan.equipment.ahrs.Solution (1000), body FRD.
struct AhrsSolution {
  static constexpr std::uint16_t kId = 1000;
  static constexpr std::uint64_t kSignature = 0x72A63A3C6F41FA9BULL;
  static constexpr std::uint16_t kMaxBytes = 84;
  static constexpr std::size_t kMaxCovariance = 9;

  struct Covariance {
    std::array<float, kMaxCovariance> values{};
    std::uint8_t len = 0;  // 0 unknown, 1 scalar, 3 diagonal, 9 full
  };

  std::uint64_t timestamp_usec = 0;
  std::array<float, 4> orientation_xyzw{};
  Covariance orientation_covariance;
  std::array<float, 3> angular_velocity{};
  Covariance angular_velocity_covariance;
  std::array<float, 3> linear_acceleration{};
  Covariance linear_acceleration_covariance;  // tail array
};

template <typename T>
[[nodiscard]] constexpr DataTypeInfo type_info() {
  return DataTypeInfo{T::kId, T::kSignature, T::kMaxBytes};
}

[[nodiscard]] std::size_t encode(const NodeStatus& m, std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode(const RawImu& m, std::span<std::uint8_t> out);
[[nodiscard]] std::size_t encode(const AhrsSolution& m, std::span<std::uint8_t> out);

[[nodiscard]] bool decode(std::span<const std::uint8_t> payload, NodeStatus& m);
[[nodiscard]] bool decode(std::span<const std::uint8_t> payload, RawImu& m);
[[nodiscard]] bool decode(std::span<const std::uint8_t> payload, AhrsSolution& m);

}  // namespace saflip::drivers::can::dronecan
