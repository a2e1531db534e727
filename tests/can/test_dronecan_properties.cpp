// DroneCAN float16 and DSDL bit packing as properties (notes/can-dronecan.md): the golden vectors
// pin a few dozen values; here every float16 and a few thousand random floats and field sequences
// are checked against the rules written out again in the test:
//   - float16 is IEEE binary16, rounded to nearest with exact halves away from zero (libcanard and
//     pydronecan both), NaN encoded as 0x7FFF (0xFFFF with the sign bit); the raw cast overflows to inf, the saturated
//     cast clamps every magnitude above 65504 (inf included) to 65504;
//   - a field of n bits is its little-endian bytes, the partial last byte left-shifted by
//     8 - (n mod 8), and the fields' bits fill the buffer MSB first.
// A failure names its seed; SAFLIP_PROPERTY_SEED=<n> replays from base seed n.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "saflip/dronecan/bit_codec.hpp"
#include "saflip/dronecan/float16.hpp"

namespace dc = saflip::drivers::can::dronecan;

namespace {

std::string hex(std::uint32_t v) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s = "0x";
  for (int shift = 28; shift >= 0; shift -= 4) {
    s += kDigits[(v >> static_cast<unsigned>(shift)) & 0xFU];
  }
  return s;
}

std::uint32_t base_seed() {
  const char* env = std::getenv("SAFLIP_PROPERTY_SEED");
  return env != nullptr ? static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10)) : 20'260'617U;
}

// binary16 -> double by the format's definition.
double half_value(std::uint16_t h) {
  const int exponent = (h >> 10U) & 0x1F;
  const int mantissa = h & 0x3FF;
  const double sign = (h & 0x8000U) != 0 ? -1.0 : 1.0;
  if (exponent == 0) {
    return sign * std::ldexp(mantissa, -24);
  }
  if (exponent == 31) {
    return mantissa == 0 ? sign * std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  }
  return sign * std::ldexp(1024 + mantissa, exponent - 25);
}

// float -> binary16 by the rule above (raw cast: no clamp). Exact in double: q has at most 24
// significant bits and adding 0.5 to it is exact.
std::uint16_t reference_f16(float f) {
  if (std::isnan(f)) {
    return std::signbit(f) ? 0xFFFF : 0x7FFF;  // the sign is kept, as libcanard does
  }
  const std::uint16_t sign = std::signbit(f) ? 0x8000 : 0;
  const double a = std::abs(static_cast<double>(f));
  std::uint32_t bits = 0;
  if (a < std::ldexp(1.0, -14)) {
    bits = static_cast<std::uint32_t>(std::floor(std::ldexp(a, 24) + 0.5));  // subnormal (0x400: normal)
  } else if (std::isinf(a)) {
    bits = 0x7C00;
  } else {
    int e = 0;
    (void)std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1)
    --e;                      // a = 1.f 2^e
    auto m = static_cast<std::uint32_t>(std::floor(std::ldexp(a, 10 - e) + 0.5));
    if (m == 2048) {
      m = 1024;
      ++e;
    }
    bits = e + 15 >= 31 ? 0x7C00U : (static_cast<std::uint32_t>(e + 15) << 10U) | (m - 1024U);
  }
  return static_cast<std::uint16_t>(std::min<std::uint32_t>(bits, 0x7C00U) | sign);
}

std::uint16_t reference_f16_saturated(float f) {
  if (!std::isnan(f) && std::abs(f) > 65504.0F) {
    return std::signbit(f) ? 0xFBFF : 0x7BFF;
  }
  return reference_f16(f);
}

// Random floats of every magnitude (uniform bits), and exact half-way points between neighbouring
// halves, where the rounding rule shows.
float random_float(std::mt19937& rng, int i) {
  if (i % 3 != 0) {
    return std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
  }
  const auto h = static_cast<std::uint16_t>(rng() % 0x7BFFU);  // finite, below the largest
  const double lo = half_value(h);
  const double hi = half_value(static_cast<std::uint16_t>(h + 1));
  const double mid = (lo + hi) / 2.0;
  const float f = static_cast<float>(mid);
  return (rng() & 1U) != 0 ? -f : f;
}

TEST(Float16Properties, GivenEveryHalf_WhenWidened_ThenTheValueIsTheFormatsAndItNarrowsBackToItself) {
  for (std::uint32_t u = 0; u <= 0xFFFF; ++u) {
    const auto h = static_cast<std::uint16_t>(u);
    const float f = dc::f32_from_f16(h);
    const double expected = half_value(h);
    SCOPED_TRACE("half " + hex(u));
    if (std::isnan(expected)) {
      ASSERT_TRUE(std::isnan(f));
      EXPECT_EQ(dc::f16_from_f32(f), (h & 0x8000U) != 0 ? 0xFFFF : 0x7FFF);
      continue;
    }
    ASSERT_EQ(static_cast<double>(f), expected);
    ASSERT_EQ(std::signbit(f), (h & 0x8000U) != 0);
    ASSERT_EQ(dc::f16_from_f32(f), h);
    const std::uint16_t saturated = std::isinf(f) ? (std::signbit(f) ? 0xFBFF : 0x7BFF) : h;
    ASSERT_EQ(dc::f16_from_f32_saturated(f), saturated);
  }
}

TEST(Float16Properties, GivenRandomFloatsAndExactHalves_WhenNarrowed_ThenRoundedToNearestWithHalvesAwayFromZero) {
  const std::uint32_t seed = base_seed();
  std::mt19937 rng(seed);
  for (int i = 0; i < 20'000; ++i) {
    const float f = random_float(rng, i);
    SCOPED_TRACE("seed " + std::to_string(seed) + " case " + std::to_string(i) + " value bits " +
                 hex(std::bit_cast<std::uint32_t>(f)));
    ASSERT_EQ(dc::f16_from_f32(f), reference_f16(f));
    ASSERT_EQ(dc::f16_from_f32_saturated(f), reference_f16_saturated(f));
  }
}

// One field of a random message: width 1..64, signed or not.
struct Field {
  unsigned bits = 0;
  bool is_signed = false;
  std::uint64_t value = 0;  // the low `bits` bits are written
};

std::uint64_t mask(unsigned bits) {
  return bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1U;
}

// The wire bits of one field, in order, by the DSDL rule.
void append_reference_bits(const Field& f, std::vector<bool>& out) {
  const std::uint64_t v = f.value & mask(f.bits);
  for (unsigned byte = 0; byte * 8 < f.bits; ++byte) {
    const auto b = static_cast<std::uint8_t>(v >> (8U * byte));
    const unsigned n = std::min(8U, f.bits - 8U * byte);
    const auto shifted = static_cast<std::uint8_t>(b << (8U - n));  // partial byte: left-aligned
    for (unsigned k = 0; k < n; ++k) {
      out.push_back(((shifted >> (7U - k)) & 1U) != 0);
    }
  }
}

TEST(DsdlBitsProperties, GivenRandomFieldSequences_WhenPackedAndRead_ThenBytesFollowTheRuleAndValuesRoundTrip) {
  const std::uint32_t seed0 = base_seed() + 1U;
  for (int i = 0; i < 400; ++i) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(i);
    std::mt19937_64 rng(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::vector<Field> fields(1 + rng() % 12);
    std::vector<bool> bits;
    for (Field& f : fields) {
      f.bits = 1 + static_cast<unsigned>(rng() % 64);
      f.is_signed = (rng() & 1U) != 0;
      f.value = rng();
      append_reference_bits(f, bits);
    }
    std::vector<std::uint8_t> expected((bits.size() + 7) / 8, 0);
    for (std::size_t k = 0; k < bits.size(); ++k) {
      if (bits[k]) {
        expected[k / 8] = static_cast<std::uint8_t>(expected[k / 8] | (0x80U >> (k % 8)));
      }
    }
    std::vector<std::uint8_t> buf(expected.size(), 0);
    dc::BitWriter w(buf);
    for (const Field& f : fields) {
      if (f.is_signed) {
        w.put_signed(static_cast<std::int64_t>(f.value), f.bits);
      } else {
        w.put_unsigned(f.value, f.bits);
      }
    }
    ASSERT_FALSE(w.overflow());
    ASSERT_EQ(w.bit_length(), bits.size());
    ASSERT_EQ(buf, expected);

    dc::BitReader r(buf);
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const Field& f = fields[k];
      if (f.is_signed) {
        const std::uint64_t low = f.value & mask(f.bits);
        const bool negative = f.bits < 64 && ((low >> (f.bits - 1)) & 1U) != 0;
        const auto want = static_cast<std::int64_t>(negative ? low | ~mask(f.bits) : low);
        ASSERT_EQ(r.get_signed(f.bits), want) << "field " << k << " of " << f.bits << " bits";
      } else {
        ASSERT_EQ(r.get_unsigned(f.bits), f.value & mask(f.bits)) << "field " << k << " of " << f.bits << " bits";
      }
    }
    EXPECT_FALSE(r.underflow());
    EXPECT_EQ(r.bits_left(), buf.size() * 8 - bits.size());
  }
}

TEST(DsdlBitsProperties, GivenRandomFloatFields_WhenPackedAndRead_ThenFloat32IsExactAndFloat16IsTheSaturatedCast) {
  const std::uint32_t seed = base_seed() + 2U;
  std::mt19937 rng(seed);
  for (int i = 0; i < 2'000; ++i) {
    const float a = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    const float b = random_float(rng, i);
    SCOPED_TRACE("seed " + std::to_string(seed) + " case " + std::to_string(i));
    std::array<std::uint8_t, 7> buf{};
    dc::BitWriter w(buf);
    w.put_unsigned(rng() & 7U, 3);  // unaligned, as in real messages
    w.put_f32(a);
    w.put_f16(b);
    ASSERT_FALSE(w.overflow());
    dc::BitReader r(buf);
    (void)r.get_unsigned(3);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(r.get_f32()), std::bit_cast<std::uint32_t>(a));
    const float got = r.get_f16();
    const float want = static_cast<float>(half_value(reference_f16_saturated(b)));
    if (std::isnan(b)) {
      ASSERT_TRUE(std::isnan(got));
    } else {
      ASSERT_EQ(got, want);
    }
  }
}

}  // namespace
