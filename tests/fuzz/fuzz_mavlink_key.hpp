#pragma once
// The signing key fuzz_mavlink's parser uses, shared with the seed writer so that the seed's
// signed frames verify.
#include "saflip/mavlink/frame.hpp"

namespace saflip::fuzz {

inline constexpr drivers::mavlink::SigningKey kMavlinkFuzzKey = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11,
                                                                 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22,
                                                                 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};

}  // namespace saflip::fuzz
