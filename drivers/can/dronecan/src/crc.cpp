#include "saflip/dronecan/crc.hpp"

#include <array>

namespace saflip::drivers::can::dronecan {

std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) {
  std::uint32_t c = crc;
  for (const std::uint8_t b : bytes) {
    c ^= static_cast<std::uint32_t>(b) << 8U;
    for (int i = 0; i < 8; ++i) {
      c = (c & 0x8000U) != 0 ? ((c << 1U) ^ 0x1021U) : (c << 1U);
    }
    c &= 0xFFFFU;
  }
  return static_cast<std::uint16_t>(c);
}

std::uint16_t crc_seed(std::uint64_t signature) {
  std::array<std::uint8_t, 8> le{};
  for (std::size_t i = 0; i < le.size(); ++i) {
    le[i] = static_cast<std::uint8_t>(signature >> (8 * i));
  }
  return crc16_add(kCrcInit, le);
}

}  // namespace saflip::drivers::can::dronecan
