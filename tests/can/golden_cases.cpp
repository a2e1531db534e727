#include "golden_cases.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace saflip::test::can {

const nlohmann::json& golden() {
  static const nlohmann::json doc = [] {
    const std::string path = std::string(SAFLIP_SHARED_DATA) + "/dronecan/golden.json";
    std::ifstream in(path);
    if (!in) {
      ADD_FAILURE() << "cannot open " << path;
      return nlohmann::json();
    }
    return nlohmann::json::parse(in);
  }();
  return doc;
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::string to_hex(const std::uint8_t* data, std::size_t len) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < len; ++i) {
    s += digits[data[i] >> 4U];
    s += digits[data[i] & 0xFU];
  }
  return s;
}

std::vector<hal::CanFrame> golden_frames(const nlohmann::json& c, std::int64_t t0_ns) {
  std::vector<hal::CanFrame> frames;
  for (const auto& f : c.at("frames")) {
    hal::CanFrame fr;
    fr.id = static_cast<std::uint32_t>(std::stoul(f.at("id_hex").get<std::string>(), nullptr, 16));
    fr.extended = true;
    const auto data = from_hex(f.at("data_hex").get<std::string>());
    fr.len = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), fr.data.begin());
    fr.t_ns = t0_ns + static_cast<std::int64_t>(frames.size()) * 100'000;
    frames.push_back(fr);
  }
  return frames;
}

}  // namespace saflip::test::can
