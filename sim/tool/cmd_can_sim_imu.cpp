// `saflip can sim-imu`: the simulator's DroneCAN IMU node (sim/devices, the same one `saflip sim
// run` flies with) on a SocketCAN interface. Publishes RawIMU at --rate from a motion profile and
// NodeStatus once a second, through a fault injector (drop, corrupt, reorder frames).
#include <ctime>
#include <iostream>
#include <map>
#include <optional>
#include <random>

#include "cmd_can.hpp"
#include "cmd_can_profile.hpp"
#include "commands.hpp"
#include "saflip/sim/devices/dronecan_imu_node.hpp"

namespace saflip::tool::can {
using nlohmann::json;

namespace {

struct SimImuOptions {
  std::string iface;
  int node = 0;
  double rate_hz = 0.0;
  std::string profile;
  double drop = 0.0;
  double corrupt = 0.0;
  double reorder = 0.0;
  double stop_after_s = 0.0;
  std::uint64_t seed = 1;
};

// hal::CanBus decorator that damages outgoing traffic like a bad bus would. Reorder holds a frame
// back and sends it after the next one.
class FaultyBus final : public hal::CanBus {
 public:
  FaultyBus(hal::CanBus& bus, const SimImuOptions& o) : bus_(bus), opt_(o), rng_(o.seed) {}

  int send(const hal::CanFrame& frame) override {
    if (chance(opt_.drop)) {
      ++stats_["dropped"];
      return 1;
    }
    hal::CanFrame f = frame;
    if (chance(opt_.corrupt) && f.len > 1) {
      // Damage a data byte, never the tail: the frame still looks like DroneCAN.
      const auto byte = std::uniform_int_distribution<int>(0, f.len - 2)(rng_);
      f.data[static_cast<std::size_t>(byte)] ^=
          static_cast<std::uint8_t>(1U << std::uniform_int_distribution<int>(0, 7)(rng_));
      ++stats_["corrupted"];
    }
    if (!held_ && chance(opt_.reorder)) {
      held_ = f;
      ++stats_["reordered"];
      return 1;
    }
    const int rc = forward(f);
    if (held_) {
      const hal::CanFrame h = *held_;
      held_.reset();
      (void)forward(h);
    }
    return rc;
  }
  void flush() {
    if (held_) {
      (void)forward(*held_);
      held_.reset();
    }
  }
  int receive(std::span<hal::CanFrame> out) override { return bus_.receive(out); }
  [[nodiscard]] bool fd_enabled() const override { return bus_.fd_enabled(); }
  [[nodiscard]] hal::CanBusHealth health() const override { return bus_.health(); }
  [[nodiscard]] const std::map<std::string, std::uint64_t>& stats() const { return stats_; }

 private:
  bool chance(double p) { return p > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  int forward(const hal::CanFrame& f) {
    const int rc = bus_.send(f);
    ++stats_[rc > 0 ? "frames_sent" : (rc == 0 ? "bus_full" : "send_errors")];
    return rc;
  }

  hal::CanBus& bus_;
  const SimImuOptions& opt_;
  std::mt19937_64 rng_;
  std::optional<hal::CanFrame> held_;
  std::map<std::string, std::uint64_t> stats_{{"frames_sent", 0}, {"dropped", 0},  {"corrupted", 0},
                                              {"reordered", 0},   {"bus_full", 0}, {"send_errors", 0}};
};

int run_sim_imu(const SimImuOptions& opt) {
  ImuProfile profile = ImuProfile::builtin();
  if (!opt.profile.empty()) {
    std::string error;
    if (!ImuProfile::load(opt.profile, profile, error)) {
      std::cerr << "saflip can sim-imu: --profile " << error << "\n";
      return kExitBadInput;
    }
  }
  drivers::can::SocketCanConfig cfg;
  cfg.want_fd = false;
  drivers::can::SocketCan socket(cfg);
  if (!open_bus(socket, opt.iface, "sim-imu")) {
    return kExitBadInput;
  }
  FaultyBus bus(socket, opt);
  install_stop_handlers();
  const std::int64_t start = mono_ns();
  const auto period_ns = static_cast<std::int64_t>(1e9 / opt.rate_hz);
  const std::int64_t t_end = opt.stop_after_s > 0 ? start + static_cast<std::int64_t>(opt.stop_after_s * 1e9) : 0;
  sim::devices::DroneCanImuNode imu({static_cast<std::uint8_t>(opt.node), opt.rate_hz}, bus, start);
  std::uint64_t late = 0;
  std::int64_t next = start;
  while (!stop_requested() && (t_end == 0 || next < t_end)) {
    const timespec ts{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const std::int64_t now = mono_ns();
    imu.heartbeat(now);
    const ProfileKey k = profile.at(now);
    imu.publish(now, {k.omega_flu_rad_s, k.f_flu_m_s2});
    // Fixed cadence; after a stall skip the missed ticks instead of bursting (DESIGN 6).
    next += period_ns;
    if (now - next > period_ns) {
      late += static_cast<std::uint64_t>((now - next) / period_ns);
      next += ((now - next) / period_ns) * period_ns;
    }
  }
  bus.flush();
  json summary = {
      {"raw_imu_transfers", imu.samples()}, {"node_status", imu.node_status_sent()}, {"skipped_ticks", late}};
  for (const auto& [key, value] : bus.stats()) {
    summary[key] = value;
  }
  std::cerr << json{{"sim_imu", summary}}.dump() << "\n";
  return 0;
}

}  // namespace

void add_sim_imu_command(CLI::App& can, int& exit_code) {
  auto opt = std::make_shared<SimImuOptions>();
  auto* cmd =
      can.add_subcommand("sim-imu", "Simulated DroneCAN IMU node: RawIMU from a motion profile, NodeStatus, faults");
  cmd->add_option("--iface", opt->iface, "SocketCAN interface, e.g. vcan0")->required();
  cmd->add_option("--node", opt->node, "DroneCAN node id of the IMU (1..127; avoid 126/127, kept for tools)")
      ->required()
      ->check(CLI::Range(1, 127));
  cmd->add_option("--rate", opt->rate_hz, "RawIMU rate in Hz (1..1000)")->required()->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--profile", opt->profile,
                  "CSV t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z (body FLU, rad/s, m/s^2); repeats, locked to "
                  "CLOCK_MONOTONIC. Default: a built-in 4 s loop");
  cmd->add_option("--drop", opt->drop, "Probability of dropping each frame")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--corrupt", opt->corrupt, "Probability of flipping a bit in each frame")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--reorder", opt->reorder, "Probability of swapping a frame with the next")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--stop-after", opt->stop_after_s, "Stop after S seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->seed, "Seed of the fault injector (reproducible runs)");
  cmd->callback([opt, &exit_code] { exit_code = run_sim_imu(*opt); });
}

}  // namespace saflip::tool::can
