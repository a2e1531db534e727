// `saflip sim calib-data --output DIR [--poses N] [--seed S]`: camera-LiDAR calibration pairs
// with known truth for saflip-calib lidar-camera (issue 12); see saflip/sim/calib_data.
#include <iostream>

#include "commands.hpp"
#include "saflip/sim/calib_data/calib_pairs.hpp"

namespace saflip::tool {

void add_sim_calib_data_command(CLI::App& sim, int& exit_code) {
  auto opt = std::make_shared<sim::CalibDataOptions>();
  auto* cmd = sim.add_subcommand("calib-data", "Synthetic camera-LiDAR calibration pairs with known truth");
  cmd->add_option("--output", opt->output_dir, "Folder for NAME.png + NAME.pcd pairs, camera.yaml, truth.yaml")
      ->required();
  cmd->add_option("--poses", opt->poses, "Board poses")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", opt->seed, "Random seed")->capture_default_str();
  cmd->add_option("--range-noise-m", opt->range_noise_m, "LiDAR range noise, 1 sigma")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--fixed-attitude", opt->fixed_attitude, "Every board at one attitude (a degenerate set)");
  cmd->callback([opt, &exit_code] {
    std::string error;
    if (!sim::write_calib_data(*opt, error)) {
      std::cerr << "saflip sim calib-data: " << error << "\n";
      exit_code = kExitBadInput;
      return;
    }
    std::cout << "saflip sim calib-data: " << opt->poses << " pairs in " << opt->output_dir << "\n";
    exit_code = 0;
  });
}

}  // namespace saflip::tool
