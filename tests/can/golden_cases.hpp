#pragma once
// Loads ../shared/data/dronecan/golden.json (made with pydronecan, not by us) for the CAN tests.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "saflip/hal/can.hpp"

namespace saflip::test::can {

/// The whole golden.json; fails the calling test (ADD_FAILURE) and returns null when unreadable.
const nlohmann::json& golden();
std::vector<std::uint8_t> from_hex(const std::string& hex);
std::string to_hex(const std::uint8_t* data, std::size_t len);
/// The case's frames as received classic extended frames, stamped t0_ns + 100 us * index.
std::vector<hal::CanFrame> golden_frames(const nlohmann::json& c, std::int64_t t0_ns = 1'000'000);

}  // namespace saflip::test::can
