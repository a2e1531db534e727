#include "saflip/sim/serve/serve_runner.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "saflip/rt/log/flight_log.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/run/mission_outcome.hpp"
#include "saflip/sim/run/sim_imu.hpp"
#include "saflip/sim/run/sim_lidar.hpp"
#include "saflip/sim/run/sim_rig.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/socketcan/socketcan.hpp"

namespace saflip::sim {
namespace {

namespace fs = std::filesystem;
namespace mav = drivers::mavlink;
namespace foxglove = rt::log::foxglove;

constexpr int kStepsPerCycle = 4;                    // 20 ms: LiDAR packets go out in 50 Hz bursts
constexpr std::int64_t kFwSilentNs = 2'000'000'000;  // no heartbeat this long: the firmware has stopped
constexpr double kLateS = 0.02;                      // a step this late is counted (a LiDAR burst's period)

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until(std::int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// One non-blocking UDP socket: ours for MAVLink (bound), or an unbound sender for the LiDAR.
class UdpPort {
 public:
  UdpPort() = default;
  UdpPort(const UdpPort&) = delete;
  UdpPort& operator=(const UdpPort&) = delete;
  UdpPort(UdpPort&&) = delete;
  UdpPort& operator=(UdpPort&&) = delete;
  ~UdpPort() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  bool open(const std::string& bind_ip, std::uint16_t bind_port, std::string& error) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
      error = std::string("socket: ") + std::strerror(errno);
      return false;
    }
    if (bind_ip.empty()) {
      return true;
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(bind_port);
    if (inet_pton(AF_INET, bind_ip.c_str(), &a.sin_addr) != 1) {
      error = bind_ip + ": expected a dotted IPv4 address";
      return false;
    }
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      error = "bind " + bind_ip + ":" + std::to_string(bind_port) + ": " + std::strerror(errno);
      return false;
    }
    return true;
  }
  bool send_to(const sockaddr_in& to, std::span<const std::uint8_t> bytes) const {
    return ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
           static_cast<ssize_t>(bytes.size());
  }
  /// One datagram, or -1 when none is waiting.
  ssize_t receive(std::span<std::uint8_t> buf) const { return ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT); }

 private:
  int fd_ = -1;
};

// The IMU node's bus, which can be cut (the node stops: no RawIMU, no NodeStatus).
class SwitchableBus final : public hal::CanBus {
 public:
  explicit SwitchableBus(hal::CanBus& bus) : bus_(bus) {}
  int send(const hal::CanFrame& frame) override {
    if (off_) {
      ++withheld_;
      return 1;  // as sent: the node does not know its transceiver is cut
    }
    return bus_.send(frame);
  }
  int receive(std::span<hal::CanFrame> out) override { return bus_.receive(out); }
  [[nodiscard]] bool fd_enabled() const override { return bus_.fd_enabled(); }
  [[nodiscard]] hal::CanBusHealth health() const override { return bus_.health(); }
  void set_off(bool off) { off_ = off; }
  [[nodiscard]] std::uint64_t withheld() const { return withheld_; }

 private:
  hal::CanBus& bus_;
  bool off_ = false;
  std::uint64_t withheld_ = 0;
};

bool address(const std::string& ip, std::uint16_t port, sockaddr_in& out) {
  out = {};
  out.sin_family = AF_INET;
  out.sin_port = htons(port);
  return inet_pton(AF_INET, ip.c_str(), &out.sin_addr) == 1;
}

// The firmware's STATUSTEXT lines: "saflip: <STATE>: <reason>[ <landmark>][ (detail)]".
struct ParsedText {
  bool has_state = false;
  core::MissionState state = core::MissionState::kIdle;
  bool has_reason = false;
  core::EventReason reason = core::EventReason::kStarted;
  std::uint32_t landmark = 0;
};

ParsedText parse_text(const std::string& text) {
  ParsedText p;
  const std::string prefix = "saflip: ";
  if (text.rfind(prefix, 0) != 0) {
    return p;
  }
  const std::string body = text.substr(prefix.size());
  const std::size_t colon = body.find(": ");
  if (colon == std::string::npos) {
    return p;
  }
  const std::string head = body.substr(0, colon);
  const std::string rest = body.substr(colon + 2);
  if (head == "mission ended") {
    for (int s = 0; s <= static_cast<int>(core::MissionState::kAbort); ++s) {
      if (rest == core::to_string(static_cast<core::MissionState>(s))) {
        p.has_state = true;
        p.state = static_cast<core::MissionState>(s);
      }
    }
    return p;
  }
  for (int s = 0; s <= static_cast<int>(core::MissionState::kAbort); ++s) {
    if (head == core::to_string(static_cast<core::MissionState>(s))) {
      p.has_state = true;
      p.state = static_cast<core::MissionState>(s);
    }
  }
  if (!p.has_state) {
    return p;
  }
  // The longest reason name that starts the rest ("landmark reached" is inside "first landmark reached").
  std::size_t best = 0;
  for (int r = 0; r <= static_cast<int>(core::EventReason::kCommandedReturn); ++r) {
    const std::string name = core::to_string(static_cast<core::EventReason>(r));
    if (rest.rfind(name, 0) == 0 && name.size() > best) {
      best = name.size();
      p.has_reason = true;
      p.reason = static_cast<core::EventReason>(r);
    }
  }
  if (p.has_reason &&
      (p.reason == core::EventReason::kFirstLandmarkReached || p.reason == core::EventReason::kLandmarkReached)) {
    p.landmark = static_cast<std::uint32_t>(std::strtoul(rest.c_str() + best, nullptr, 10));
  }
  return p;
}

// The newest run folder the firmware made under its log_dir since `since`.
std::string newest_run_dir(const std::string& log_dir, fs::file_time_type since) {
  std::error_code ec;
  std::string best;
  fs::file_time_type best_t{};
  for (const auto& e : fs::directory_iterator(log_dir, ec)) {
    if (!e.is_directory(ec) || !fs::exists(e.path() / "captures.csv", ec)) {
      continue;
    }
    const auto t = fs::last_write_time(e.path(), ec);
    if (!ec && t >= since && (best.empty() || t > best_t)) {
      best = e.path().string();
      best_t = t;
    }
  }
  return best;
}

// captures.csv: sequence -> sweep (the firmware's own account of which sweep each image is in).
std::map<std::uint32_t, int> read_capture_sweeps(const std::string& path, long& rows) {
  std::map<std::uint32_t, int> sweeps;
  std::ifstream in(path);
  std::string line;
  rows = -1;
  if (!in || !std::getline(in, line)) {
    return sweeps;
  }
  rows = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    ++rows;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) {
      cells.push_back(cell);
    }
    if (cells.size() >= 8) {  // sequence,time_s,x_m,y_m,z_m,yaw_deg,landmark,sweep,...
      sweeps[static_cast<std::uint32_t>(std::strtoul(cells[0].c_str(), nullptr, 10))] =
          static_cast<int>(std::strtol(cells[7].c_str(), nullptr, 10));
    }
  }
  return sweeps;
}

}  // namespace

bool serve_mission(const SimMission& m, const ServeOptions& o, ServeResult& result, std::string& error) {
  result = ServeResult{};
  const auto say = [&o](const std::string& s) {
    if (o.say) {
      o.say(s);
    }
  };
  std::unique_ptr<World> world = build_world(m, error);
  if (!world) {
    return false;
  }
  const std::string out_dir = o.out_root + "/" + m.name;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    error = out_dir + ": cannot create the output folder: " + ec.message();
    return false;
  }

  // Devices on real links.
  UdpPort mavlink_port;
  UdpPort lidar_port;
  sockaddr_in fw_mavlink{};
  sockaddr_in fw_lidar{};
  if (!address(o.fw_address, o.fw_mavlink_port, fw_mavlink) || !address(o.fw_address, o.lidar_port, fw_lidar)) {
    error = "--fw-address " + o.fw_address + ": expected a dotted IPv4 address";
    return false;
  }
  if (!mavlink_port.open(o.fw_address, o.mavlink_port, error)) {
    error = "--mavlink-port: " + error;
    return false;
  }
  if (!lidar_port.open("", 0, error)) {
    error = "lidar: " + error;
    return false;
  }
  drivers::can::SocketCanConfig can_cfg;
  can_cfg.want_fd = false;
  drivers::can::SocketCan can(can_cfg);
  if (const drivers::can::OpenResult r = can.open(o.can_iface); r != drivers::can::OpenResult::kOk) {
    error = "--can " + o.can_iface + ": " + drivers::can::open_result_name(r) + " (" + std::strerror(can.last_errno()) +
            ")";
    return false;
  }

  const std::int64_t t0 = kSimT0Ns;
  // Simulated seconds since the start, leading the operator's lines (tests time the reactions).
  const auto stamp = [](std::int64_t t_ns) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f s ", static_cast<double>(t_ns - kSimT0Ns) * 1e-9);
    return std::string(buf);
  };
  Multirotor vehicle(m.vehicle, m.start, t0);
  MemoryDatagramLink lidar_link(512, drivers::velodyne::kPacketBytes, 32);
  SimLidarConfig lidar_cfg = lidar_config(m);
  lidar_cfg.cast_threads = 1;  // a 20 ms burst is a dozen packets: threads would only compete with the firmware
  SimVelodyne lidar(*world, lidar_cfg, lidar_link, t0);
  SwitchableBus imu_bus(can);
  SimImu imu(SimImuConfig{o.imu_node_id, m.sim.imu_rate_hz}, imu_bus, t0);
  const ServeFaults& fault = o.faults;
  std::mt19937_64 rng(fault.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto chance = [&](double p) { return p > 0.0 && uniform(rng) < p; };
  std::vector<std::uint8_t> held_packet;  // reorder: sent after the next one

  // Records, as sim run keeps them.
  const CameraModel camera{m.mission.params.view.hfov_rad, m.mission.params.view.vfov_rad,
                           m.mission.params.view.camera_yaw_rad};
  rt::log::FlightLog log;
  if (!log.open(out_dir + "/flight.mcap", error)) {
    return false;
  }
  log.landmarks(t0, std::span<const Eigen::Vector3d>(m.mission.route.waypoints_map_m.data(), m.mission.route.count));
  std::vector<Eigen::Vector3d> path{vehicle.state().p_map_m};
  std::vector<Capture> captures;
  std::vector<Eigen::Vector2d> distance_series;
  std::vector<ReportEvent> report_events;
  std::vector<core::MissionEvent> events;
  core::MissionState state = core::MissionState::kIdle;
  int sweep_id = 0;
  bool vertical_switch = false;
  bool ended = false;
  core::ViewPose last_reference = vehicle.reference();
  std::int64_t t = t0;

  SimAutopilotConfig ac;
  ac.kind = o.autopilot;
  ac.offboard_loss_s = o.offboard_loss_s;
  SimAutopilotEvents ev;
  ev.send = [&](std::span<const std::uint8_t> bytes) { (void)mavlink_port.send_to(fw_mavlink, bytes); };
  ev.text = [&](std::int64_t t_ns, std::uint8_t severity, const std::string& text) {
    say(stamp(t_ns) + "fw: " + text);
    const double t_s = static_cast<double>(t_ns - t0) * 1e-9;
    report_events.push_back({t_s, text});
    const ParsedText p = parse_text(text);
    if (!p.has_state) {
      return;
    }
    const core::MissionState before = state;
    state = p.state;
    if (p.has_reason) {
      core::MissionEvent e;
      e.t_ns = t_ns;
      e.state = p.state;
      e.reason = p.reason;
      e.landmark = p.landmark;
      events.push_back(e);
      if (p.reason == core::EventReason::kHorizontalSweep) {
        ++sweep_id;
        vertical_switch = false;
      } else if (p.reason == core::EventReason::kVerticalSwitch) {
        vertical_switch = true;
      }
    }
    (void)log.event(t_ns, core::to_string(before), core::to_string(state), text,
                    severity <= 4 ? foxglove::LogLevel::kWarning : foxglove::LogLevel::kInfo);
    if (state == core::MissionState::kDone || state == core::MissionState::kAbort) {
      ended = true;
    }
  };
  ev.capture = [&](std::int64_t t_ns, std::uint32_t seq) {
    Capture c;
    c.reference_id = seq;
    c.sweep = state == core::MissionState::kInspect && !vertical_switch ? sweep_id : -1;
    c.t_ns = t_ns;
    c.pose = vehicle.true_view_pose();
    c.reference = vehicle.reference();
    captures.push_back(c);
    (void)log.capture(t_ns, seq, c.pose, foxglove::Rgba{0.2, 0.6, 1.0, 1.0});
  };
  ev.mode = [&](std::int64_t t_ns, const std::string& mode) { say(stamp(t_ns) + "autopilot: mode " + mode); };
  SimAutopilot autopilot(ac, vehicle, ev);

  const double timeout_s = o.timeout_s > 0.0 ? o.timeout_s : m.sim.max_duration_s;
  const auto t_end = t0 + static_cast<std::int64_t>(timeout_s * 1e9);
  const auto fs_start = fs::file_time_type::clock::now();
  mav::Parser parser;
  mav::Frame frame;
  std::array<std::uint8_t, 2048> rx{};
  std::vector<TimedViewPose> track{{t, vehicle.true_view_pose()}};
  std::int64_t next_log = t0;
  std::int64_t next_distance = t0;
  std::int64_t next_progress = t0;
  std::int64_t ended_at = -1;
  const std::int64_t wall0 = mono_ns();
  double window_lag_s = 0.0;  // since the last progress line
  std::int64_t handover = -1;
  bool imu_was_off = false;
  bool heartbeat_on = true;
  bool operator_paused = false;
  say("serving " + m.name + ": LiDAR -> " + o.fw_address + ":" + std::to_string(o.lidar_port) + ", IMU node " +
      std::to_string(o.imu_node_id) + " on " + o.can_iface + ", " +
      (o.autopilot == AutopilotKind::kPx4 ? "PX4" : "ArduPilot") + " on udp " + std::to_string(o.mavlink_port) +
      " -> " + std::to_string(o.fw_mavlink_port) + "; waiting for saflip-fw's setpoints");
  for (std::uint64_t step = 1;; ++step) {
    const auto wall_due = wall0 + static_cast<std::int64_t>(static_cast<double>(t - t0) / o.rate);
    const std::int64_t now = mono_ns();
    if (now < wall_due) {
      sleep_until(wall_due);
    } else {
      const double lag_s = static_cast<double>(now - wall_due) * 1e-9;
      result.max_lag_s = std::max(result.max_lag_s, lag_s);
      window_lag_s = std::max(window_lag_s, lag_s);
      result.late_steps += lag_s > kLateS ? 1U : 0U;
    }
    // The link first: what the firmware sent during the last step.
    for (;;) {
      const ssize_t n = mavlink_port.receive(rx);
      if (n < 0) {
        break;
      }
      ++result.mavlink_datagrams;
      std::span<const std::uint8_t> in(rx.data(), static_cast<std::size_t>(n));
      for (;;) {
        const mav::ParseEvent pe = parser.parse(in, frame);
        if (pe == mav::ParseEvent::kNeedMore) {
          break;
        }
        if (pe == mav::ParseEvent::kFrame) {
          autopilot.handle(frame, t);
        }
      }
      (void)parser.end_of_datagram();
    }
    vehicle.step(kVehicleStepNs);
    t += kVehicleStepNs;
    track.push_back({t, vehicle.true_view_pose()});
    if (handover < 0 && autopilot.companion_in_control()) {
      handover = t;
      result.handover_s = static_cast<double>(t - t0) * 1e-9;
    }
    if (handover >= 0) {
      const double since_s = static_cast<double>(t - handover) * 1e-9;
      const auto within = [since_s](double at_s, double for_s) {
        return at_s >= 0.0 && since_s >= at_s && since_s < at_s + for_s;
      };
      const bool imu_off = within(fault.imu_stop_at_s, fault.imu_stop_for_s);
      if (imu_off != imu_was_off) {
        say(stamp(t) + (imu_off ? "fault: the IMU node stops" : "fault: the IMU node is back"));
        imu_was_off = imu_off;
      }
      imu_bus.set_off(imu_off);
      if (fault.heartbeat_stop_at_s >= 0.0 && since_s >= fault.heartbeat_stop_at_s && heartbeat_on) {
        say(stamp(t) + "fault: the autopilot's heartbeat stops");
        autopilot.set_heartbeat(false);
        heartbeat_on = false;
      }
      const bool paused = within(fault.offboard_pause_at_s, fault.offboard_pause_for_s);
      if (paused && !operator_paused && !ended) {
        say(stamp(t) + "fault: the operator switches out of the companion's mode");
        autopilot.take_control_back(t);
        operator_paused = true;
      } else if (!paused && operator_paused && !ended) {
        say(stamp(t) + "fault: the operator hands control back");
        operator_paused = !autopilot.engage(t);
      }
    }
    imu.advance(t, vehicle.state());
    autopilot.tick(t);
    if (step % kStepsPerCycle == 0) {
      lidar.advance(track);
      track.erase(track.begin(), track.end() - 1);
      for (int k = lidar_link.receive(); k > 0; k = lidar_link.receive()) {
        for (int i = 0; i < k; ++i) {
          const hal::Datagram d = lidar_link.datagram(static_cast<std::size_t>(i));
          ++result.lidar_packets;
          if (chance(fault.lidar_drop)) {
            ++result.lidar_dropped;
            continue;
          }
          if (held_packet.empty() && chance(fault.lidar_reorder)) {
            held_packet.assign(d.payload.begin(), d.payload.end());
            ++result.lidar_reordered;
            continue;
          }
          const int copies = chance(fault.lidar_duplicate) ? 2 : 1;
          result.lidar_duplicated += static_cast<std::uint64_t>(copies - 1);
          for (int c = 0; c < copies; ++c) {
            result.lidar_send_failures += lidar_port.send_to(fw_lidar, d.payload) ? 0U : 1U;
          }
          if (!held_packet.empty()) {
            result.lidar_send_failures += lidar_port.send_to(fw_lidar, held_packet) ? 0U : 1U;
            held_packet.clear();
          }
        }
      }
    }
    path.push_back(vehicle.state().p_map_m);
    if (!vehicle.reference().p_map_m.isApprox(last_reference.p_map_m, 0.0) ||
        vehicle.reference().yaw_rad != last_reference.yaw_rad) {
      last_reference = vehicle.reference();
      (void)log.reference(t, last_reference);
    }
    if (t >= next_log) {
      next_log += 100'000'000;
      (void)log.vehicle_pose(t, vehicle.true_pose());
      (void)log.pose_estimate(t, vehicle.estimate().to_pose());
    }
    if (t >= next_distance && state == core::MissionState::kInspect) {
      next_distance += 500'000'000;
      if (const auto d = true_viewing_distance(*world, camera, vehicle.true_view_pose(), 150.0)) {
        distance_series.emplace_back(static_cast<double>(t - t0) * 1e-9, *d);
      }
    }
    if (t >= next_progress) {
      next_progress += 10'000'000'000;
      char lag[32];
      std::snprintf(lag, sizeof lag, "%.3f", window_lag_s);
      say("t = " + std::to_string(static_cast<int>(static_cast<double>(t - t0) * 1e-9)) + " s, " +
          core::to_string(state) + ", autopilot " + autopilot.mode_name() + ", " + std::to_string(captures.size()) +
          " images, behind real time by up to " + lag + " s");
      window_lag_s = 0.0;
    }
    if (ended && ended_at < 0) {
      ended_at = t;
      result.done_seen = state == core::MissionState::kDone;
      autopilot.take_control_back(t);  // the operator takes the vehicle back: the firmware finishes
    }
    if (ended_at >= 0) {
      const bool silent = t - std::max(autopilot.last_companion_heartbeat_ns(), ended_at) > kFwSilentNs;
      if (silent || t - ended_at > static_cast<std::int64_t>(o.fw_exit_wait_s * 1e9)) {
        result.fw_stopped = silent;
        break;
      }
    }
    if (t >= t_end) {
      say("timeout after " + std::to_string(timeout_s) + " s");
      break;
    }
    if (o.stop_requested && o.stop_requested()) {
      say("stopped by a signal");
      break;
    }
  }
  const mav::ParserCounters& pc = parser.counters();
  result.mavlink_frames = pc.frames;
  result.mavlink_dropped = pc.dropped_total();
  result.mavlink_garbage_bytes = pc.garbage_bytes;
  result.link = autopilot.counters();
  result.imu_samples = imu.samples();
  result.imu_send_failures = imu.send_failures();
  result.imu_frames_withheld = imu_bus.withheld();
  if (!log.close(error)) {
    return false;
  }

  // The firmware's own files of this flight, beside ours; its captures.csv says which sweep each
  // image belongs to (texts may come late or be rate-limited).
  const std::string fw_log_dir = o.fw_log_dir.empty() ? out_dir + "/fw_log" : o.fw_log_dir;
  result.fw_run_dir = newest_run_dir(fw_log_dir, fs_start - std::chrono::seconds(5));
  if (!result.fw_run_dir.empty()) {
    const auto sweeps = read_capture_sweeps(result.fw_run_dir + "/captures.csv", result.captures_csv_rows);
    for (Capture& c : captures) {
      if (const auto it = sweeps.find(c.reference_id); it != sweeps.end()) {
        c.sweep = it->second;
      }
    }
    for (const char* name : {"captures.csv", "flight.mcap"}) {
      const std::string to = out_dir + "/" + (std::string(name) == "flight.mcap" ? "fw_flight.mcap" : name);
      fs::copy_file(result.fw_run_dir + "/" + name, to, fs::copy_options::overwrite_existing, ec);
      if (ec) {
        say("warning: " + result.fw_run_dir + "/" + name + ": " + ec.message());
      }
    }
  } else {
    say("warning: no log folder of this flight under " + fw_log_dir + " (saflip-fw's log_dir): sweeps from its texts");
  }

  FlightRecordView record;
  record.camera = camera;
  record.captures = captures;
  record.path = path;
  record.distance_series = distance_series;
  record.report_events = report_events;
  record.events = events;
  record.state = state;
  record.duration_s = static_cast<double>(path.size() - 1) * static_cast<double>(kVehicleStepNs) * 1e-9;
  record.out_dir = out_dir;
  const FlightScore score = score_flight_record(m, *world, record, result.run);
  result.run.wall_s = static_cast<double>(mono_ns() - wall0) * 1e-9;
  result.run.metrics.sim_speedup = result.run.wall_s > 0.0 ? result.run.metrics.duration_s / result.run.wall_s : 0.0;
  result.run.lidar_packets = result.lidar_packets;
  result.run.imu_samples = result.imu_samples;
  return write_flight_record_files(m, *world, record, score, result.run, error);
}

}  // namespace saflip::sim
