#pragma once
// Sub-commands of saflip-calib. Each registers itself and stores its exit code when it runs:
// 0 success, 1 a calibration that failed its quality gates (its file is still written, marked
// failed), 2 bad input (a file, flag or data; the message names it).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace saflip::calib::tool {

inline constexpr int kExitGateFailed = 1;
inline constexpr int kExitBadInput = 2;

void add_intrinsics_command(CLI::App& app, int& exit_code);
void add_check_command(CLI::App& app, int& exit_code);
void add_lidar_camera_command(CLI::App& app, int& exit_code);

/// Expands each --images argument: a glob pattern ('DIR/*.jpg'), a directory (its .jpg, .jpeg,
/// .png, .bmp, .tif, .tiff files) or a file. Sorted, duplicates removed. False with `error` when
/// an argument matches nothing.
bool expand_images(const std::vector<std::string>& args, std::vector<std::string>& out, std::string& error);

}  // namespace saflip::calib::tool
