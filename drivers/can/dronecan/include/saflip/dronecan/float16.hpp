#pragma once
// IEEE binary16 conversion exactly as pydronecan and libcanard do it, so saflip's frames are
// bit-identical to the reference: exact ties round away from zero (not to even) and NaN becomes
// 0x7FFF (data/dronecan/README.md, "float16 behaviour"). All functions: pure, no allocation, O(1).

#include <cstdint>

namespace saflip::drivers::can::dronecan {

/// Raw conversion (pydronecan f16_from_f32 / canardConvertNativeFloatToFloat16): no clamping,
/// values >= 65520 in magnitude become infinity.
[[nodiscard]] std::uint16_t f16_from_f32(float value);

/// What a DSDL `float16` (saturated) field serialises, following pydronecan: every non-NaN value,
/// infinities included, is clamped to [-65504, 65504] before conversion.
[[nodiscard]] std::uint16_t f16_from_f32_saturated(float value);

/// Half -> float (pydronecan f32_from_f16): exact, exponent 31 gives inf/NaN.
[[nodiscard]] float f32_from_f16(std::uint16_t half);

}  // namespace saflip::drivers::can::dronecan
