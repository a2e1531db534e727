#include "golden_json.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace saflip::test::mavlink {
using nlohmann::json;

json load_golden() {
  const std::string path = std::string(SAFLIP_SHARED_DATA) + "/mavlink/golden.json";
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  return json::parse(in);
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::string to_hex(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4U];
    s += digits[p[i] & 15U];
  }
  return s;
}

double golden_number(const json& v) {
  if (v.is_string()) {
    const auto s = v.get<std::string>();
    return s == "NaN" ? std::numeric_limits<double>::quiet_NaN() : std::stod(s);
  }
  return v.get<double>();
}

std::vector<json> golden_array(const json& v) {
  std::vector<json> out;
  for (const json& e : v) {
    if (e.is_string()) {
      const auto s = e.get<std::string>();
      const auto x = s.find(" x ");
      if (x != std::string::npos) {
        const int n = std::stoi(s.substr(0, x));
        for (int i = 0; i < n; ++i) {
          out.emplace_back(std::stod(s.substr(x + 3)));
        }
        continue;
      }
    }
    out.push_back(e);
  }
  return out;
}

namespace {

template <typename T>
bool set_int(T& f, const json& v) {
  if (v.is_string()) {
    if constexpr (std::is_signed_v<T>) {
      f = static_cast<T>(std::stoll(v.get<std::string>()));
    } else {
      f = static_cast<T>(std::stoull(v.get<std::string>()));
    }
    return true;
  }
  if (!v.is_number_integer()) {
    return false;
  }
  f = v.get<T>();
  return true;
}

}  // namespace

bool set_field(std::uint8_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::int8_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::uint16_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::uint32_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::int32_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::uint64_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(std::int64_t& f, const json& v) {
  return set_int(f, v);
}
bool set_field(float& f, const json& v) {
  if (!v.is_number() && !v.is_string()) {
    return false;
  }
  f = static_cast<float>(golden_number(v));
  return true;
}
bool set_field(std::array<char, 50>& f, const json& v) {
  if (!v.is_string()) {
    return false;
  }
  const auto s = v.get<std::string>();
  if (s.size() > f.size()) {
    return false;
  }
  f.fill('\0');
  std::memcpy(f.data(), s.data(), s.size());
  return true;
}

::testing::AssertionResult field_equals(float f, const json& v) {
  const auto want = static_cast<float>(golden_number(v));
  if (std::isnan(want) ? std::isnan(f) : f == want) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "decoded " << f << ", golden " << v.dump();
}

::testing::AssertionResult field_equals(const std::array<char, 50>& f, const json& v) {
  const std::string got(f.data(), strnlen(f.data(), f.size()));
  if (got == v.get<std::string>()) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "decoded \"" << got << "\", golden " << v.dump();
}

::testing::AssertionResult same_value(const json& got, const json& want) {
  const auto fail = [&] { return ::testing::AssertionFailure() << "got " << got.dump() << ", want " << want.dump(); };
  if (want.is_array()) {
    const auto w = golden_array(want);
    const auto g = got.is_array() ? golden_array(got) : std::vector<json>{};
    if (g.size() != w.size()) {
      return fail();
    }
    for (std::size_t i = 0; i < w.size(); ++i) {
      auto r = same_value(g[i], w[i]);
      if (!r) {
        return r << " at [" << i << "]";
      }
    }
    return ::testing::AssertionSuccess();
  }
  if (want.is_string() && want.get<std::string>() != "NaN") {
    // A 64-bit integer (as a number or a string on the other side), or text.
    const std::string w = want.get<std::string>();
    const std::string g = got.is_string() ? got.get<std::string>() : got.dump();
    return g == w ? ::testing::AssertionSuccess() : fail();
  }
  if (!(got.is_number() || got.is_string()) || !(want.is_number() || want.is_string())) {
    return fail();
  }
  const auto a = static_cast<float>(golden_number(got));
  const auto b = static_cast<float>(golden_number(want));
  return (std::isnan(a) && std::isnan(b)) || a == b ? ::testing::AssertionSuccess() : fail();
}

}  // namespace saflip::test::mavlink
