#pragma once
// Sub-commands of the host tool `saflip`. Each registers itself on the app and, when it runs,
// stores its exit code: 0 success, 2 bad input (file, flag or data), 1 internal failure.
// Messages for people go to stderr and name the file, key or flag and what was expected.

#include <CLI/CLI.hpp>

namespace saflip::tool {

/// Exit code for bad input: a missing or malformed file, a bad flag value (DESIGN 11).
inline constexpr int kExitBadInput = 2;

void add_version_command(CLI::App& app, int& exit_code);
void add_sim_command(CLI::App& app, int& exit_code);
/// `saflip sim reconstruct`, registered on the `sim` sub-command.
void add_sim_reconstruct_command(CLI::App& sim_cmd, int& exit_code);
/// `saflip sim calib-data`, on the `sim` sub-command.
void add_sim_calib_data_command(CLI::App& sim, int& exit_code);
void add_plan_command(CLI::App& app, int& exit_code);
void add_lidar_command(CLI::App& app, int& exit_code);
void add_can_command(CLI::App& app, int& exit_code);
void add_mavlink_command(CLI::App& app, int& exit_code);

}  // namespace saflip::tool
