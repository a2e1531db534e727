#include "firmware.hpp"

#include <cstdio>

namespace saflip::fw {

int run_firmware(const FwConfig& cfg) {
  std::fprintf(stderr, "saflip-fw: %s: the device wiring is not in this build yet\n", cfg.source.c_str());
  return 1;
}

}  // namespace saflip::fw
