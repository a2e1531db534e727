#pragma once
// DroneCAN transfer CRC: CRC-16-CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final
// XOR), seeded per data type by running it over the 64-bit signature, little-endian.
// All functions: pure, no allocation, O(bytes), any thread.

#include <cstdint>
#include <span>

namespace saflip::drivers::can::dronecan {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// Continues `crc` over `bytes`.
[[nodiscard]] std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes);

/// The transfer-CRC seed of a data type: crc16_add(kCrcInit, signature as 8 LE bytes).
[[nodiscard]] std::uint16_t crc_seed(std::uint64_t signature);

}  // namespace saflip::drivers::can::dronecan
