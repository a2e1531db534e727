// Entry point of saflip-calib (DESIGN 1: the integrator, before flights): camera intrinsics and
// field of view, and their check on fresh images.
#include <cstdio>
#include <exception>

#include "commands.hpp"

namespace saflip::calib::tool {
namespace {

int run(int argc, char** argv) {
  CLI::App app{"saflip-calib: camera calibration for saflip (intrinsics, field of view, checks)"};
  app.require_subcommand(1);
  int exit_code = 0;
  add_intrinsics_command(app, exit_code);
  add_check_command(app, exit_code);
  add_lidar_camera_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;  // a bad flag is bad input
  }
  return exit_code;
}

}  // namespace
}  // namespace saflip::calib::tool

int main(int argc, char** argv) {
  try {
    return saflip::calib::tool::run(argc, argv);
  } catch (const std::exception& e) {
    // Not 1 (a calibration that failed its gates) nor 2 (bad input): something inside broke.
    std::fprintf(stderr, "saflip-calib: internal error: %s\n", e.what());
    return 3;
  }
}
