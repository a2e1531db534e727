// Entry point of the host tool `saflip` (DESIGN 1, 7): composition root for its sub-commands.
#include <cstdio>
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

}  // namespace saflip::tool

int main(int argc, char** argv) {
  CLI::App app{"saflip: host tool of the Surface Adaptive First-Look Inspection Planner"};
  app.require_subcommand(1);
  int exit_code = 0;
  // Sub-commands, one line each.
  saflip::tool::add_version_command(app, exit_code);
  saflip::tool::add_sim_command(app, exit_code);
  saflip::tool::add_plan_command(app, exit_code);
  saflip::tool::add_lidar_command(app, exit_code);
  saflip::tool::add_can_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad flags are bad input: CLI11's own codes are replaced by the documented 2.
    app.exit(e);
    return saflip::tool::kExitBadInput;
  }
  return exit_code;
}
