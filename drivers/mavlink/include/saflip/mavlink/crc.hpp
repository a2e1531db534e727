#pragma once
// MAVLink's checksum: CRC-16/MCRF4XX (X.25: poly 0x1021 reflected, init 0xFFFF, no final XOR)
// over frame bytes 1 .. 9 + len, then the message's CRC_EXTRA byte. Check value of "123456789"
// is 0x6F91. All functions: pure, no allocation, O(bytes), any thread.

#include <cstdint>
#include <span>

namespace saflip::drivers::mavlink {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// Continues `crc` over one byte.
[[nodiscard]] std::uint16_t crc_accumulate(std::uint16_t crc, std::uint8_t byte);
/// Continues `crc` over `bytes`.
[[nodiscard]] std::uint16_t crc_accumulate(std::uint16_t crc, std::span<const std::uint8_t> bytes);

}  // namespace saflip::drivers::mavlink
