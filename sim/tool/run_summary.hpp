#pragma once
// The summary table `saflip sim run` and `saflip sim serve` print after a flight.

#include "saflip/sim/run/sim_runner.hpp"

namespace saflip::tool {

/// Prints the flight's metrics under "<command>: <mission> (<file>)" to stdout.
void print_run_summary(const char* command, const sim::SimMission& m, const sim::RunResult& r);

}  // namespace saflip::tool
