// `saflip sim serve MISSION.yaml --write-fw-config FILE [--autopilot px4|ardupilot] [--rate R]`:
// the simulator on real sockets for the real saflip-fw (issue 11; sim/serve). Writes the
// firmware's configuration first, then serves until the mission ends, and writes out/<mission>/
// as `sim run` does, plus serve.json (the link's counters) and the firmware's own files.
//
// Exit codes: 0 flown and scored (the summary and metrics.json say how it went); 2 bad flags or
// files, a device that cannot be opened; 1 an output that cannot be written.
#include <arpa/inet.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmd_can.hpp"
#include "commands.hpp"
#include "run_summary.hpp"
#include "saflip/fw/fw_config.hpp"
#include "saflip/sim/serve/serve_runner.hpp"

namespace saflip::tool {
namespace {

namespace fs = std::filesystem;

struct ServeCliOptions {
  sim::ServeOptions serve;
  std::vector<double> imu_stop;
  std::vector<double> offboard_pause;
  std::string autopilot = "px4";
  std::string fw_config;
  bool quiet = false;
};

nlohmann::json link_json(const sim::ServeResult& r) {
  const sim::SimAutopilotCounters& c = r.link;
  return {{"mavlink",
           {{"datagrams", r.mavlink_datagrams},
            {"frames", r.mavlink_frames},
            {"dropped", r.mavlink_dropped},
            {"garbage_bytes", r.mavlink_garbage_bytes},
            {"frames_handled", c.frames},
            {"foreign_frames", c.foreign_frames},
            {"unhandled_frames", c.unhandled_frames},
            {"setpoints", c.setpoints},
            {"setpoints_ignored", c.setpoints_ignored},
            {"camera_commands", c.camera_commands},
            {"camera_triggers", c.camera_triggers},
            {"commands_unsupported", c.commands_unsupported},
            {"texts", c.texts},
            {"timesync_answers", c.timesync_answers},
            {"companion_heartbeats", c.companion_heartbeats},
            {"mode_changes", c.mode_changes},
            {"offboard_losses", c.offboard_losses},
            {"heartbeats_sent", c.heartbeats_sent},
            {"poses_sent", c.poses_sent}}},
          {"lidar", {{"packets", r.lidar_packets}, {"send_failures", r.lidar_send_failures}}},
          {"imu", {{"samples", r.imu_samples}, {"send_failures", r.imu_send_failures}}},
          {"faults",
           {{"lidar_dropped", r.lidar_dropped},
            {"lidar_duplicated", r.lidar_duplicated},
            {"lidar_reordered", r.lidar_reordered},
            {"imu_frames_withheld", r.imu_frames_withheld}}},
          {"handover_s", r.handover_s},
          {"max_lag_s", r.max_lag_s},
          {"late_steps", r.late_steps},
          {"done_seen", r.done_seen},
          {"fw_stopped", r.fw_stopped},
          {"fw_run_dir", r.fw_run_dir},
          {"captures_csv_rows", r.captures_csv_rows},
          {"final_state", r.run.metrics.final_state}};
}

int run_serve(ServeCliOptions& opt) {
  const char* cmd = "saflip sim serve";
  if (opt.autopilot == "px4") {
    opt.serve.autopilot = sim::AutopilotKind::kPx4;
  } else if (opt.autopilot == "ardupilot") {
    opt.serve.autopilot = sim::AutopilotKind::kArduPilot;
  } else {
    std::cerr << cmd << ": --autopilot " << opt.autopilot << ": expected px4 or ardupilot\n";
    return kExitBadInput;
  }
  sim::ServeFaults& faults = opt.serve.faults;
  if (!opt.imu_stop.empty()) {
    faults.imu_stop_at_s = opt.imu_stop[0];
    faults.imu_stop_for_s = opt.imu_stop[1];
  }
  if (!opt.offboard_pause.empty()) {
    faults.offboard_pause_at_s = opt.offboard_pause[0];
    faults.offboard_pause_for_s = opt.offboard_pause[1];
  }
  in_addr probe{};
  if (inet_pton(AF_INET, opt.serve.fw_address.c_str(), &probe) != 1) {
    std::cerr << cmd << ": --fw-address " << opt.serve.fw_address << ": expected a dotted IPv4 address\n";
    return kExitBadInput;
  }
  sim::SimMission mission;
  std::string error;
  if (!sim::load_sim_mission(opt.serve.mission_path, mission, error)) {
    std::cerr << cmd << ": " << error << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  const std::string mission_abs = fs::absolute(opt.serve.mission_path, ec).lexically_normal().string();
  const std::string out_dir = opt.serve.out_root + "/" + mission.name;
  if (opt.serve.fw_log_dir.empty()) {
    opt.serve.fw_log_dir = out_dir + "/fw_log";
  }
  const std::string log_abs = fs::absolute(opt.serve.fw_log_dir, ec).lexically_normal().string();
  const std::string yaml = sim::fw_config_yaml(mission, opt.serve, mission_abs, log_abs);
  // What saflip-fw --check will say of it, before anyone starts the firmware on it.
  fw::FwConfig check;
  if (!fw::parse_fw_config(yaml, opt.fw_config, fs::path(opt.fw_config).parent_path().string(), "", "", check, error)) {
    std::cerr << cmd << ": the firmware configuration for " << mission.name << " does not load: " << error << "\n";
    return kExitBadInput;
  }
  {
    std::ofstream f(opt.fw_config);
    f << yaml;
    if (!f.flush()) {
      std::cerr << cmd << ": --write-fw-config " << opt.fw_config << ": cannot write the file\n";
      return kExitBadInput;
    }
  }
  std::cerr << cmd << ": wrote " << opt.fw_config << "; start the firmware with: saflip-fw --config " << opt.fw_config
            << "\n";
  can::install_stop_handlers();
  opt.serve.stop_requested = [] { return can::stop_requested(); };
  if (!opt.quiet) {
    opt.serve.say = [cmd](const std::string& s) { std::fprintf(stderr, "%s: %s\n", cmd, s.c_str()); };
  }
  sim::ServeResult result;
  if (!sim::serve_mission(mission, opt.serve, result, error)) {
    std::cerr << cmd << ": " << error << "\n";
    return error.rfind("--", 0) == 0 || error.find(mission.source) != std::string::npos ? kExitBadInput : 1;
  }
  {
    std::ofstream f(out_dir + "/serve.json");
    f << link_json(result).dump(2) << "\n";
    if (!f.flush()) {
      std::cerr << cmd << ": " << out_dir << "/serve.json: cannot write the file\n";
      return 1;
    }
  }
  if (!opt.quiet) {
    print_run_summary(cmd, mission, result.run);
    std::printf("  %-34s %llu sent, %llu rows in captures.csv\n", "camera triggers",
                static_cast<unsigned long long>(result.link.camera_triggers),
                result.captures_csv_rows < 0 ? 0ULL : static_cast<unsigned long long>(result.captures_csv_rows));
    std::printf("  %-34s %llu datagrams, %llu frames, %llu dropped, %llu garbage bytes\n", "mavlink in",
                static_cast<unsigned long long>(result.mavlink_datagrams),
                static_cast<unsigned long long>(result.mavlink_frames),
                static_cast<unsigned long long>(result.mavlink_dropped),
                static_cast<unsigned long long>(result.mavlink_garbage_bytes));
  }
  return 0;
}

}  // namespace

void add_sim_serve_command(CLI::App& sim_cmd, int& exit_code) {
  auto opt = std::make_shared<ServeCliOptions>();
  sim::ServeOptions& s = opt->serve;
  auto* cmd = sim_cmd.add_subcommand(
      "serve", "Serve a mission's simulated LiDAR, IMU, autopilot and camera on real sockets for saflip-fw");
  cmd->add_option("mission", s.mission_path, "Mission file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--write-fw-config", opt->fw_config, "Write the saflip-fw configuration for these devices here first")
      ->required();
  cmd->add_option("--autopilot", opt->autopilot,
                  "px4 (ODOMETRY, OFFBOARD) or ardupilot (LOCAL_POSITION_NED + "
                  "ATTITUDE_QUATERNION, GUIDED); default px4");
  cmd->add_option("--rate", s.rate,
                  "Simulated seconds per wall second (default 1; saflip-fw keeps CLOCK_MONOTONIC time, so other "
                  "rates stretch its sensor rates and timeouts)")
      ->check(CLI::Range(0.1, 10.0));
  cmd->add_option("--out", s.out_root, "Folder for out/<mission>/ results (default: out)");
  cmd->add_option("--can", s.can_iface, "SocketCAN interface of the IMU (default vcan0)");
  cmd->add_option("--fw-address", s.fw_address, "IPv4 address saflip-fw listens on (default 127.0.0.1)");
  cmd->add_option("--lidar-port", s.lidar_port, "saflip-fw's LiDAR UDP port (default 2368)")
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--fw-mavlink-port", s.fw_mavlink_port, "saflip-fw's MAVLink UDP port (default 14540)")
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--mavlink-port", s.mavlink_port, "the simulated autopilot's MAVLink UDP port (default 14580)")
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--timeout", s.timeout_s,
                  "Stop after S simulated seconds (default: the mission's sim.max_duration_s)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--offboard-loss", s.offboard_loss_s, "PX4's COM_OF_LOSS_T in seconds (default 1)")
      ->check(CLI::Range(0.1, 60.0));
  cmd->add_option("--fw-log-dir", s.fw_log_dir,
                  "saflip-fw's log_dir, to copy its flight log and captures.csv (default <out>/<mission>/fw_log, "
                  "as the written configuration says)");
  // Faults (issue 11.2); times in seconds after the firmware got control (OFFBOARD / GUIDED).
  sim::ServeFaults& f = s.faults;
  cmd->add_option("--lidar-drop", f.lidar_drop, "Fault: probability each LiDAR packet is lost")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--lidar-duplicate", f.lidar_duplicate, "Fault: probability a LiDAR packet is sent twice")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--lidar-reorder", f.lidar_reorder, "Fault: probability a LiDAR packet comes after the next")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--imu-stop", opt->imu_stop, "Fault: AT,FOR - the IMU node goes silent AT s for FOR s")
      ->expected(2)
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--heartbeat-stop", f.heartbeat_stop_at_s, "Fault: the autopilot's heartbeat stops AT s, for good")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--offboard-pause", opt->offboard_pause,
                  "Fault: AT,FOR - the operator switches out of OFFBOARD / GUIDED AT s and back after FOR s")
      ->expected(2)
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fault-seed", f.seed, "Seed of the LiDAR fault draws (reproducible runs)");
  cmd->add_flag("--quiet", opt->quiet, "No progress lines and no summary table");
  cmd->callback([opt, &exit_code] { exit_code = run_serve(*opt); });
}

}  // namespace saflip::tool
