#pragma once
// `saflip sim serve`: the simulator as a separate process on real sockets, for the real
// `saflip-fw` (DESIGN 7, 10; issue 11). The same world, vehicle and devices as `saflip sim run`,
// stepped in real time (or `rate` times real time) at the vehicle's 200 Hz:
//
//   world (Embree) -> SimVelodyne packets -> UDP to the firmware's LiDAR port
//   vehicle        -> SimImu (the DroneCAN IMU node) -> SocketCAN (vcan0)
//   vehicle        <-> SimAutopilot (PX4 / ArduCopter + camera) <-> MAVLink 2 UDP
//
// Before the flight it writes the firmware's configuration matching these devices
// (fw_config_yaml). The flight ends when the firmware's STATUSTEXT says DONE or ABORT (the
// simulated operator then takes control back, so the firmware finishes and exits), at the
// timeout, or on a stop request. It then scores the flight from ground truth with sim run's
// scoring and writes out/<mission>/ (metrics.json, report.html, flight.mcap, serve.json) plus,
// from the firmware's log folder, its flight log (fw_flight.mcap) and captures.csv.
//
// Host code: allocates; one thread (SimVelodyne's pool casts inside it).

#include <cstdint>
#include <functional>
#include <string>

#include "saflip/sim/run/sim_mission.hpp"
#include "saflip/sim/run/sim_runner.hpp"
#include "saflip/sim/serve/sim_autopilot.hpp"

namespace saflip::sim {

/// Faults injected into the simulated devices and autopilot (issue 11.2). Times are seconds after
/// the autopilot handed control to the firmware (OFFBOARD / GUIDED entered); < 0: never.
struct ServeFaults {
  double lidar_drop = 0.0;            // probability a LiDAR packet is not sent
  double lidar_duplicate = 0.0;       // probability a packet is sent twice
  double lidar_reorder = 0.0;         // probability a packet is held back and sent after the next
  double imu_stop_at_s = -1.0;        // the IMU node goes silent (RawIMU and NodeStatus) ...
  double imu_stop_for_s = 0.0;        // ... for this long
  double heartbeat_stop_at_s = -1.0;  // the autopilot stops sending HEARTBEAT, for good
  double offboard_pause_at_s = -1.0;  // the operator switches to POSCTL / LOITER ...
  double offboard_pause_for_s = 0.0;  // ... and back to OFFBOARD / GUIDED after this long
  std::uint64_t seed = 1;
};

struct ServeOptions {
  std::string mission_path;  // the mission file (the firmware's configuration names it)
  AutopilotKind autopilot = AutopilotKind::kPx4;
  double rate = 1.0;  // simulated seconds per wall second
  std::string out_root = "out";
  std::string fw_address = "127.0.0.1";   // where saflip-fw listens
  std::uint16_t lidar_port = 2368;        // saflip-fw's LiDAR port
  std::uint16_t fw_mavlink_port = 14540;  // saflip-fw's MAVLink port
  std::uint16_t mavlink_port = 14580;     // ours
  std::string can_iface = "vcan0";
  std::uint8_t imu_node_id = 42;
  double timeout_s = 0.0;        // 0: the mission's sim.max_duration_s
  double offboard_loss_s = 1.0;  // PX4 COM_OF_LOSS_T
  double fw_exit_wait_s = 10.0;  // after DONE: how long the firmware may take to stop beating
  std::string fw_log_dir;        // the firmware's log_dir; empty: <out>/<name>/fw_log
  ServeFaults faults{};
  std::function<bool()> stop_requested;         // optional: SIGINT / SIGTERM
  std::function<void(const std::string&)> say;  // operator's view (stderr)
};

struct ServeResult {
  RunResult run;
  SimAutopilotCounters link{};
  std::uint64_t mavlink_datagrams = 0;
  std::uint64_t mavlink_frames = 0;
  std::uint64_t mavlink_dropped = 0;        // frames the parser refused (all reasons)
  std::uint64_t mavlink_garbage_bytes = 0;  // bytes that were no frame at all
  std::uint64_t lidar_packets = 0;
  std::uint64_t lidar_send_failures = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_send_failures = 0;
  std::uint64_t lidar_dropped = 0;  // injected faults
  std::uint64_t lidar_duplicated = 0;
  std::uint64_t lidar_reordered = 0;
  std::uint64_t imu_frames_withheld = 0;
  double handover_s = -1.0;      // when the firmware got control (simulated s since start)
  double max_lag_s = 0.0;        // how far the simulation fell behind its wall-clock schedule
  std::uint64_t late_steps = 0;  // steps more than 20 ms behind it (it catches up: no step is skipped)
  bool done_seen = false;
  bool fw_stopped = false;  // the firmware's heartbeat stopped after the mission ended
  std::string fw_run_dir;   // the firmware's log folder of this flight ("" when not found)
  long captures_csv_rows = -1;
};

/// The saflip-fw configuration (YAML, version 1) for these devices: LiDAR model and port, the
/// DroneCAN IMU on can_iface, MAVLink UDP toward us, the mission's calibration, `log_dir` and
/// `mission_file` as absolute paths.
std::string fw_config_yaml(const SimMission& m, const ServeOptions& o, const std::string& mission_abs,
                           const std::string& log_dir_abs);

/// Flies the mission against the firmware. False with `error` (naming the flag, device or file)
/// when a device cannot be opened or a file cannot be written; a flight that did not finish is
/// still scored and returns true (see result.run.final_state).
bool serve_mission(const SimMission& m, const ServeOptions& o, ServeResult& result, std::string& error);

}  // namespace saflip::sim
