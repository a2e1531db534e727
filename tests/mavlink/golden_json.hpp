#pragma once
// Reads ../shared/data/mavlink/golden.json (frames made by node-mavlink) and moves its field
// values into and out of the codec's messages: floats are float32 values, 64-bit integers are
// strings, "NaN" is a float NaN and "20 x 0" stands for twenty zeros. Test code: may throw.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

namespace saflip::test::mavlink {

/// golden.json, parsed.
nlohmann::json load_golden();
std::vector<std::uint8_t> from_hex(const std::string& hex);
std::string to_hex(const std::uint8_t* p, std::size_t n);

/// A golden value as a double ("NaN" and numeric strings included).
double golden_number(const nlohmann::json& v);
/// A golden array with its "N x V" runs expanded.
std::vector<nlohmann::json> golden_array(const nlohmann::json& v);

/// Sets `field` from a golden value. False when the value has the wrong shape.
bool set_field(std::uint8_t& f, const nlohmann::json& v);
bool set_field(std::int8_t& f, const nlohmann::json& v);
bool set_field(std::uint16_t& f, const nlohmann::json& v);
bool set_field(std::uint32_t& f, const nlohmann::json& v);
bool set_field(std::int32_t& f, const nlohmann::json& v);
bool set_field(std::uint64_t& f, const nlohmann::json& v);
bool set_field(std::int64_t& f, const nlohmann::json& v);
bool set_field(float& f, const nlohmann::json& v);
bool set_field(std::array<char, 50>& f, const nlohmann::json& v);
template <std::size_t N>
bool set_field(std::array<float, N>& f, const nlohmann::json& v) {
  const auto a = golden_array(v);
  if (a.size() != N) {
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) {
    f[i] = static_cast<float>(golden_number(a[i]));
  }
  return true;
}

/// A value in golden notation from another source (the dump tool, node-mavlink) equals the
/// golden value: numbers as float32 (NaN equal to NaN), 64-bit integers given as strings exactly,
/// arrays element by element with "N x V" runs expanded, other strings exactly.
::testing::AssertionResult same_value(const nlohmann::json& got, const nlohmann::json& want);

/// Field equals the golden value exactly (floats as float32, NaN equal to NaN).
::testing::AssertionResult field_equals(float f, const nlohmann::json& v);
::testing::AssertionResult field_equals(const std::array<char, 50>& f, const nlohmann::json& v);
template <typename T>
requires(std::is_integral_v<T>)::testing::AssertionResult field_equals(T f, const nlohmann::json& v) {
  T want{};
  if (!set_field(want, v)) {
    return ::testing::AssertionFailure() << "golden value " << v.dump() << " is not an integer";
  }
  if (f != want) {
    return ::testing::AssertionFailure() << "decoded " << +f << ", golden " << v.dump();
  }
  return ::testing::AssertionSuccess();
}
template <std::size_t N>
::testing::AssertionResult field_equals(const std::array<float, N>& f, const nlohmann::json& v) {
  const auto a = golden_array(v);
  if (a.size() != N) {
    return ::testing::AssertionFailure() << "golden array has " << a.size() << " values, want " << N;
  }
  for (std::size_t i = 0; i < N; ++i) {
    auto r = field_equals(f[i], a[i]);
    if (!r) {
      return r << " at [" << i << "]";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace saflip::test::mavlink
