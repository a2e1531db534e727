// Entry point of the host tool `saflip` (DESIGN 1, 7): composition root for its sub-commands.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"

namespace saflip::tool {

void add_version_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("version", "Print the saflip version");
  cmd->callback([&exit_code] {
    std::printf("saflip 0.1.0\n");
    exit_code = 0;
  });
}

namespace {

int run(int argc, char** argv) {
  CLI::App app{"saflip: host tool of the Surface Adaptive First-Look Inspection Planner"};
  app.require_subcommand(1);
  int exit_code = 0;
  // Sub-commands, one line each.
  add_version_command(app, exit_code);
  add_sim_command(app, exit_code);
  add_sim_calib_data_command(*app.get_subcommand("sim"), exit_code);
  add_plan_command(app, exit_code);
  add_lidar_command(app, exit_code);
  add_can_command(app, exit_code);
  add_mavlink_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad flags are bad input: CLI11's own codes are replaced by the documented 2.
    app.exit(e);
    return kExitBadInput;
  }
  return exit_code;
}

}  // namespace
}  // namespace saflip::tool

int main(int argc, char** argv) {
  try {
    return saflip::tool::run(argc, argv);
  } catch (const std::exception& e) {
    // Whatever a sub-command lets escape is an internal failure: exit 1 (commands.hpp) with a
    // message, not std::terminate's abort.
    std::fprintf(stderr, "saflip: internal error: %s\n", e.what());
    return 1;
  }
}
