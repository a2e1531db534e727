#pragma once
// The wiring of saflip-fw: Linux drivers, MonotonicClock, executive, flight application, the
// non-real-time drainer (flight log, captures.csv) and the health summary at exit.

#include "saflip/fw/fw_config.hpp"

namespace saflip::fw {

/// Opens the devices, flies, and returns the exit code (0 done or stopped by a signal, 1 a
/// runtime failure). Start-up and shut-down allocate; the loop does not.
int run_firmware(const FwConfig& cfg);

}  // namespace saflip::fw
