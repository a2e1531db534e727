#include "saflip/mavlink/crc.hpp"

namespace saflip::drivers::mavlink {

std::uint16_t crc_accumulate(std::uint16_t crc, std::uint8_t byte) {
  // The MAVLink reference formulation of the reflected CCITT polynomial, one byte at a time.
  auto tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFFU));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4U));
  return static_cast<std::uint16_t>((crc >> 8U) ^ (static_cast<unsigned>(tmp) << 8U) ^
                                    (static_cast<unsigned>(tmp) << 3U) ^ (static_cast<unsigned>(tmp) >> 4U));
}

std::uint16_t crc_accumulate(std::uint16_t crc, std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    crc = crc_accumulate(crc, b);
  }
  return crc;
}

}  // namespace saflip::drivers::mavlink
