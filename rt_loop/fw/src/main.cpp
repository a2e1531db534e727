// saflip-fw: the firmware program (DESIGN 1, 6; issue 10).
//
//   saflip-fw --config FILE [--mission FILE] [--log-dir DIR] [--check]
//   saflip-fw --version
//
// Exit codes: 0 mission done or stopped by SIGINT / SIGTERM; 1 a runtime failure (a device that
// cannot be opened, a mission that ended in ABORT); 2 bad input (flags, configuration, mission),
// with a message naming the file, line and key.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "firmware.hpp"
#include "saflip/fw/fw_config.hpp"
#include "saflip/version.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"saflip-fw: the flight software of the Surface Adaptive First-Look Inspection Planner"};
  std::string config_path;
  std::string mission_path;
  std::string log_dir;
  bool check = false;
  namespace v = saflip::version;
  app.set_version_flag("--version",
                       "saflip-fw " + std::string(v::kVersion) + " (git " + std::string(v::kGitRevision) + ", target " +
                           std::string(v::kTarget) + ", " + std::string(v::kBuildType) + ", " +
                           std::string(v::kCompiler) + ")",
                       "print the version, git revision, target and build type, and exit");
  app.add_option("--config", config_path, "configuration file (YAML, version 1; see deploy/saflip.yaml)")->required();
  app.add_option("--mission", mission_path, "mission file: replaces the configuration's mission_file");
  app.add_option("--log-dir", log_dir, "folder for the flight log and captures.csv: replaces log_dir");
  app.add_flag("--check", check, "validate the configuration and the mission, open no device, and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad flags are bad input
  }
  saflip::fw::FwConfig cfg;
  std::string error;
  if (!saflip::fw::load_fw_config(config_path, mission_path, log_dir, cfg, error)) {
    std::fprintf(stderr, "saflip-fw: %s\n", error.c_str());
    return 2;
  }
  for (const std::string& w : cfg.warnings) {
    std::fprintf(stderr, "saflip-fw: warning: %s\n", w.c_str());
  }
  if (check) {
    // What the planner will fly with, so an integrator sees that the calibration took effect.
    const auto& view = cfg.mission.params.view;
    const Eigen::Vector3d t = cfg.T_base_lidar.translation();
    std::printf(
        "saflip-fw: %s: configuration ok; mission from %s: %u waypoints; camera FOV %.2f x %.2f deg; "
        "LiDAR in base_link at [%.3f, %.3f, %.3f] m\n",
        config_path.c_str(), cfg.mission_source.c_str(), cfg.mission.route.count, view.hfov_rad * 180.0 / M_PI,
        view.vfov_rad * 180.0 / M_PI, t.x(), t.y(), t.z());
    return 0;
  }
  return saflip::fw::run_firmware(cfg);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saflip-fw: runtime failure: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "saflip-fw: runtime failure\n");
  }
  return 1;
}
