#include "saflip/dronecan/float16.hpp"

#include <bit>
#include <cmath>

namespace saflip::drivers::can::dronecan {

std::uint16_t f16_from_f32(float value) {
  // The magic-number algorithm of libcanard: scale the exponent with one float multiply, add
  // half an ULP of the result (0x1000 after clearing the low 12 bits) and shift.
  constexpr std::uint32_t kF32Inf = 255U << 23U;
  constexpr std::uint32_t kF16Inf = 31U << 23U;
  constexpr std::uint32_t kRoundMask = ~0xFFFU;
  const float magic = std::bit_cast<float>(15U << 23U);

  std::uint32_t in = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = in & 0x80000000U;
  in ^= sign;
  std::uint16_t out = 0;
  if (in >= kF32Inf) {
    out = in > kF32Inf ? std::uint16_t{0x7FFF} : std::uint16_t{0x7C00};
  } else {
    in &= kRoundMask;
    in = std::bit_cast<std::uint32_t>(std::bit_cast<float>(in) * magic);
    in -= kRoundMask;  // adds 0x1000 modulo 2^32
    if (in > kF16Inf) {
      in = kF16Inf;
    }
    out = static_cast<std::uint16_t>(in >> 13U);
  }
  return static_cast<std::uint16_t>(out | (sign >> 16U));
}

std::uint16_t f16_from_f32_saturated(float value) {
  constexpr float kMax = 65504.0F;
  if (!std::isnan(value)) {
    value = value > kMax ? kMax : (value < -kMax ? -kMax : value);
  }
  return f16_from_f32(value);
}

float f32_from_f16(std::uint16_t half) {
  const float magic = std::bit_cast<float>((254U - 15U) << 23U);
  const float was_inf_nan = std::bit_cast<float>((127U + 16U) << 23U);
  float out = std::bit_cast<float>(static_cast<std::uint32_t>(half & 0x7FFFU) << 13U) * magic;
  std::uint32_t bits = std::bit_cast<std::uint32_t>(out);
  if (out >= was_inf_nan) {
    bits |= 255U << 23U;
  }
  bits |= static_cast<std::uint32_t>(half & 0x8000U) << 16U;
  return std::bit_cast<float>(bits);
}

}  // namespace saflip::drivers::can::dronecan
