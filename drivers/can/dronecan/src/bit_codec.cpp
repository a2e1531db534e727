#include "saflip/dronecan/bit_codec.hpp"

#include <array>
#include <bit>

#include "saflip/dronecan/float16.hpp"

namespace saflip::drivers::can::dronecan {
namespace {

bool get_bit(std::span<const std::uint8_t> src, std::size_t i) {
  return ((src[i / 8] >> (7U - i % 8U)) & 1U) != 0;
}

void set_bit(std::span<std::uint8_t> dst, std::size_t i, bool v) {
  const auto mask = static_cast<std::uint8_t>(1U << (7U - i % 8U));
  dst[i / 8] = v ? static_cast<std::uint8_t>(dst[i / 8] | mask) : static_cast<std::uint8_t>(dst[i / 8] & ~mask);
}

}  // namespace

void BitWriter::put_unsigned(std::uint64_t value, unsigned bits) {
  if (bits == 0 || bits > 64 || bit_pos_ + bits > buf_.size() * 8) {
    overflow_ = true;
    return;
  }
  if (bits < 64) {
    value &= (std::uint64_t{1} << bits) - 1U;
  }
  std::array<std::uint8_t, 8> le{};
  for (std::size_t i = 0; i < le.size(); ++i) {
    le[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  if (bits % 8 != 0) {
    le[bits / 8] = static_cast<std::uint8_t>(le[bits / 8] << (8U - bits % 8U));
  }
  for (std::size_t i = 0; i < bits; ++i) {
    set_bit(buf_, bit_pos_ + i, get_bit(le, i));
  }
  bit_pos_ += bits;
}

void BitWriter::put_f32(float value) {
  put_unsigned(std::bit_cast<std::uint32_t>(value), 32);
}

void BitWriter::put_f16(float value) {
  put_unsigned(f16_from_f32_saturated(value), 16);
}

std::uint64_t BitReader::get_unsigned(unsigned bits) {
  if (bits == 0 || bits > 64 || bits > bits_left()) {
    underflow_ = true;
    return 0;
  }
  std::array<std::uint8_t, 8> le{};
  for (std::size_t i = 0; i < bits; ++i) {
    set_bit(le, i, get_bit(buf_, bit_pos_ + i));
  }
  if (bits % 8 != 0) {
    le[bits / 8] = static_cast<std::uint8_t>(le[bits / 8] >> (8U - bits % 8U));
  }
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < le.size(); ++i) {
    value |= static_cast<std::uint64_t>(le[i]) << (8 * i);
  }
  bit_pos_ += bits;
  return value;
}

std::int64_t BitReader::get_signed(unsigned bits) {
  const std::uint64_t u = get_unsigned(bits);
  if (bits < 64 && bits > 0 && ((u >> (bits - 1)) & 1U) != 0) {
    return static_cast<std::int64_t>(u | ~((std::uint64_t{1} << bits) - 1U));
  }
  return static_cast<std::int64_t>(u);
}

float BitReader::get_f32() {
  return std::bit_cast<float>(static_cast<std::uint32_t>(get_unsigned(32)));
}

float BitReader::get_f16() {
  return f32_from_f16(static_cast<std::uint16_t>(get_unsigned(16)));
}

}  // namespace saflip::drivers::can::dronecan
