#include "firmware.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "captures_csv.hpp"
#include "mavlink_driver.hpp"
#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/mavlink_link/serial_transport.hpp"
#include "saflip/mavlink_link/udp_transport.hpp"
#include "saflip/net/udp_receiver.hpp"
#include "saflip/rt/drainer.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/rt/flight_app.hpp"
#include "saflip/rt/log/flight_log.hpp"
#include "saflip/rt/rt_setup.hpp"
#include "saflip/socketcan/socketcan.hpp"
#include "systemd_watchdog.hpp"

namespace saflip::fw {
namespace {

namespace ml = drivers::mavlink_link;
namespace net = drivers::net;

// `imu: none`: a vehicle without saflip's own IMU. FlightCycle is told not to require it.
class NoImu final : public hal::ImuSource {
 public:
  std::size_t poll(std::int64_t /*now_ns*/, std::span<hal::ImuSample> /*out*/) override { return 0; }
  [[nodiscard]] hal::ImuStatus status(std::int64_t /*now_ns*/) const override { return {}; }
};

void say(const std::string& message) {
  std::fprintf(stderr, "saflip-fw: %s\n", message.c_str());
}

std::string run_folder_name() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char name[32];
  std::strftime(name, sizeof name, "%Y%m%dT%H%M%SZ", &tm);
  return name;
}

// What the non-real-time side does with the rings: flight log, captures.csv.
struct Recorder {
  rt::log::FlightLog log;
  CapturesCsv captures;
  rt::TelemetryRing* telemetry = nullptr;
  rt::EventRing* events = nullptr;
  rt::CaptureRing* capture_ring = nullptr;
  LinkEventRing* link_events = nullptr;
  const hal::Clock* clock = nullptr;
  core::MissionState last_state = core::MissionState::kIdle;
  std::int64_t next_pose_log_ns = 0;
  std::uint64_t log_failures = 0;

  void drain() {
    rt::TelemetryFrame f;
    while (telemetry->try_pop(f)) {
      bool ok = true;
      if (f.have_pose && f.t_ns >= next_pose_log_ns) {  // 10 Hz is plenty for a pose track
        next_pose_log_ns = f.t_ns + 100'000'000;
        ok = log.pose_estimate(f.t_ns, f.vehicle.to_pose()) && ok;
        if (f.has_reference) {
          ok = log.reference(f.t_ns, f.reference) && ok;
        }
      }
      if (f.planned && f.horizon_count > 0) {
        ok = log.horizon(f.t_ns, std::span<const core::ViewPose>(f.horizon.data(), f.horizon_count)) && ok;
      }
      log_failures += ok ? 0U : 1U;
    }
    core::MissionEvent e;
    while (events->try_pop(e)) {
      std::string reason = core::to_string(e.reason);
      if (e.veto != core::VetoReason::kNone) {
        reason += std::string(" (") + core::to_string(e.veto) + ")";
      }
      if (e.stale != core::StaleSensor::kNone) {
        reason += std::string(" (") + core::to_string(e.stale) + ")";
      }
      const bool bad = e.state == core::MissionState::kHold || e.state == core::MissionState::kAbort;
      log_failures += log.event(e.t_ns, core::to_string(last_state), core::to_string(e.state), reason,
                                bad ? rt::log::foxglove::LogLevel::kWarning : rt::log::foxglove::LogLevel::kInfo)
                          ? 0U
                          : 1U;
      last_state = e.state;
    }
    ml::LinkEvent le;
    while (link_events->try_pop(le)) {
      std::string what = ml::link_event_name(le.kind);
      if (le.kind == ml::LinkEventKind::kModeChanged) {
        what += " custom_mode=" + std::to_string(le.custom_mode) + (le.armed ? " armed" : " disarmed") +
                (le.companion_mode ? " companion" : "");
      } else if (le.kind == ml::LinkEventKind::kPoseReset) {
        what += " epoch=" + std::to_string(le.reset_epoch);
      }
      log_failures += log.event(le.t_ns, "link", "link", what) ? 0U : 1U;
    }
    rt::CaptureEntry c;
    while (capture_ring->try_pop(c)) {
      captures.add(c);
      if (c.kind == rt::CaptureEntry::Kind::kRequest) {
        log_failures +=
            log.capture(c.request.t_ns, c.request.sequence, c.request.pose, rt::log::foxglove::Rgba{0.2, 0.6, 1.0, 1.0})
                ? 0U
                : 1U;
      }
    }
    captures.write_settled(clock->now_ns());
  }
};

struct Devices {
  net::UdpReceiver lidar_rx;
  std::unique_ptr<drivers::lidar_source::VelodyneSource> velodyne;
  std::unique_ptr<drivers::lidar_source::OusterSource> ouster;
  hal::LidarSource* lidar = nullptr;
  std::unique_ptr<drivers::can::SocketCan> can;
  std::unique_ptr<drivers::can::dronecan::DroneCanImuSource> dronecan;
  NoImu no_imu;
  hal::ImuSource* imu = nullptr;
  ml::UdpTransport udp;
  ml::SerialTransport serial;
  ml::Transport* transport = nullptr;
};

bool open_devices(const FwConfig& cfg, std::int64_t start_ns, Devices& d) {
  std::string error;
  net::UdpConfig u;
  u.bind_address = cfg.lidar.bind_address;
  u.port = cfg.lidar.port;
  u.source_address = cfg.lidar.source_address;
  if (!d.lidar_rx.open(u, error)) {
    say("lidar: " + error);
    return false;
  }
  for (const std::string& w : d.lidar_rx.warnings()) {
    say("warning: lidar: " + w);
  }
  if (cfg.lidar.kind == LidarModel::kOuster) {
    d.ouster = std::make_unique<drivers::lidar_source::OusterSource>();
    const char* what = "";
    if (!d.ouster->init(cfg.lidar.ouster, d.lidar_rx, what)) {
      say("lidar: " + cfg.lidar.ouster_metadata + ": " + what);
      return false;
    }
    d.lidar = d.ouster.get();
  } else {
    d.velodyne = std::make_unique<drivers::lidar_source::VelodyneSource>();
    drivers::velodyne::ScanConfig sc;
    sc.model = cfg.lidar.velodyne_model;
    if (!d.velodyne->init(sc, d.lidar_rx)) {
      say("lidar: the scan assembler refused the configuration");
      return false;
    }
    d.lidar = d.velodyne.get();
  }
  if (cfg.imu.kind == ImuKind::kNone) {
    d.imu = &d.no_imu;
  } else {
    d.can = std::make_unique<drivers::can::SocketCan>();
    const drivers::can::OpenResult r = d.can->open(cfg.imu.can_interface);
    if (r != drivers::can::OpenResult::kOk) {
      say("imu: " + cfg.imu.can_interface + ": " + drivers::can::open_result_name(r) + " (" +
          std::strerror(d.can->last_errno()) + ")");
      return false;
    }
    drivers::can::dronecan::ImuSourceConfig ic;
    ic.imu_node_id = cfg.imu.node_id;
    ic.stale_after_ns = cfg.mission.params.safety.imu_max_age_ns;
    d.dronecan = std::make_unique<drivers::can::dronecan::DroneCanImuSource>(*d.can, ic, start_ns);
    d.imu = d.dronecan.get();
  }
  if (cfg.mavlink.transport == Transport::kUdp) {
    ml::UdpTransportConfig t;
    t.bind_address = cfg.mavlink.udp_bind_address;
    t.local_port = cfg.mavlink.udp_port;
    t.peer_address = cfg.mavlink.udp_peer_address;
    t.peer_port = cfg.mavlink.udp_peer_port;
    if (!d.udp.open(t, error)) {
      say("mavlink: " + error);
      return false;
    }
    for (const std::string& w : d.udp.warnings()) {
      say("warning: mavlink: " + w);
    }
    d.transport = &d.udp;
  } else {
    ml::SerialTransportConfig s;
    s.device = cfg.mavlink.serial_device;
    s.baud = cfg.mavlink.serial_baud;
    if (!d.serial.open(s, error)) {
      say("mavlink: " + error);
      return false;
    }
    d.transport = &d.serial;
  }
  return true;
}

void print_summary(const rt::Executive& exec, const rt::FlightCycle& cycle, const rt::FlightApp& app,
                   const ml::MavlinkAutopilot& link, const Recorder& rec, const net::UdpReceiver& lidar_rx) {
  const rt::ExecutiveHealth& h = exec.health();
  std::fprintf(stderr, "saflip-fw: loop: %s\n", rt::to_text(h).c_str());
  std::fprintf(stderr,
               "saflip-fw: loop: wake-up latency p50 %.1f us p99 %.1f us max %.1f us; cycle time p50 %.1f us p99 "
               "%.1f us max %.1f us; %llu cycles, %llu overruns\n",
               static_cast<double>(h.wake_latency.p50_ns) * 1e-3, static_cast<double>(h.wake_latency.p99_ns) * 1e-3,
               static_cast<double>(h.wake_latency.max_ns) * 1e-3, static_cast<double>(h.cycle_time.p50_ns) * 1e-3,
               static_cast<double>(h.cycle_time.p99_ns) * 1e-3, static_cast<double>(h.cycle_time.max_ns) * 1e-3,
               static_cast<unsigned long long>(h.cycles), static_cast<unsigned long long>(h.overruns));
  const rt::Health& ch = cycle.health();
  std::fprintf(stderr,
               "saflip-fw: mission: %s, landmark %u; lidar: %llu scans (%llu partial), %llu packets dropped, %llu "
               "datagrams; imu: %llu samples, %llu dropped; pose resets %llu; planner refused %u scans\n",
               core::to_string(cycle.state()), cycle.planner().mission().landmark(),
               static_cast<unsigned long long>(ch.lidar_scans), static_cast<unsigned long long>(ch.lidar_partial_scans),
               static_cast<unsigned long long>(ch.lidar_dropped_packets),
               static_cast<unsigned long long>(lidar_rx.counters().datagrams),
               static_cast<unsigned long long>(ch.imu_samples), static_cast<unsigned long long>(ch.imu_dropped),
               static_cast<unsigned long long>(ch.pose_resets), ch.planner_refused_scans);
  const rt::AppCounters& a = app.counters();
  const ml::LinkCounters& l = link.counters();
  std::fprintf(stderr,
               "saflip-fw: autopilot: %llu pauses, %llu resumes, %llu heartbeat losses, %llu returns; link: %llu "
               "heartbeats, %llu setpoints, %llu texts sent, %llu send failures, %llu poses, %llu from other systems\n",
               static_cast<unsigned long long>(a.pauses), static_cast<unsigned long long>(a.resumes),
               static_cast<unsigned long long>(a.link_losses), static_cast<unsigned long long>(a.link_returns),
               static_cast<unsigned long long>(l.heartbeats_sent), static_cast<unsigned long long>(l.setpoints_sent),
               static_cast<unsigned long long>(l.texts_sent), static_cast<unsigned long long>(l.send_failed),
               static_cast<unsigned long long>(l.poses), static_cast<unsigned long long>(l.from_other_systems));
  std::fprintf(stderr,
               "saflip-fw: captures: %llu requested (%llu not sent), %llu camera replies, %llu rows in captures.csv; "
               "operator texts: %llu sent, %llu dropped; flight log: %llu write failures\n",
               static_cast<unsigned long long>(a.captures), static_cast<unsigned long long>(a.capture_send_failures),
               static_cast<unsigned long long>(a.camera_events), static_cast<unsigned long long>(rec.captures.rows()),
               static_cast<unsigned long long>(app.texts().counters().sent),
               static_cast<unsigned long long>(app.texts().counters().queue_full) +
                   static_cast<unsigned long long>(app.texts().counters().repeats_dropped),
               static_cast<unsigned long long>(rec.log_failures));
}

}  // namespace

int run_firmware(const FwConfig& cfg) {
  drivers::linux::MonotonicClock clock;
  const std::int64_t start_ns = clock.now_ns();

  // Files first: a flight without its log is not worth starting.
  const std::filesystem::path run_dir = std::filesystem::path(cfg.log_dir) / run_folder_name();
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);
  if (ec) {
    say("log_dir: " + run_dir.string() + ": " + ec.message());
    return 1;
  }
  auto rec = std::make_unique<Recorder>();
  std::string error;
  if (!rec->log.open((run_dir / "flight.mcap").string(), error) ||
      !rec->captures.open((run_dir / "captures.csv").string(), error)) {
    say(error);
    return 1;
  }
  say("logging to " + run_dir.string());
  rec->log.landmarks(
      start_ns, std::span<const Eigen::Vector3d>(cfg.mission.route.waypoints_map_m.data(), cfg.mission.route.count));

  Devices dev;
  if (!open_devices(cfg, start_ns, dev)) {
    rec->log.close(error);
    rec->captures.close();
    return 1;
  }
  ml::MavlinkAutopilotConfig mc;
  mc.sysid = cfg.mavlink.sysid;
  mc.compid = cfg.mavlink.compid;
  mc.autopilot_sysid = cfg.mavlink.autopilot_sysid;
  mc.autopilot_compid = cfg.mavlink.autopilot_compid;
  mc.camera_compid = cfg.mavlink.camera_compid;
  mc.setpoint_rate_hz = cfg.mavlink.setpoint_rate_hz;
  auto link = std::make_unique<ml::MavlinkAutopilot>(mc, *dev.transport);
  auto link_events = std::make_unique<LinkEventRing>();
  MavlinkDriver driver(*link, *link_events);

  auto telemetry = std::make_unique<rt::TelemetryRing>();
  auto events = std::make_unique<rt::EventRing>();
  auto capture_ring = std::make_unique<rt::CaptureRing>();
  auto cycle = std::make_unique<rt::FlightCycle>();
  rt::CycleConfig cc;
  cc.T_base_sensor = cfg.T_base_lidar;
  cc.imu_required = cfg.imu.kind != ImuKind::kNone;
  const rt::CycleIo io{dev.lidar, dev.imu, link.get(), link.get(), telemetry.get(), events.get()};
  if (!cycle->init(cc, cfg.mission.params, cfg.mission.route, io)) {
    say("the planner refused the mission's parameters (" + cfg.mission_source + ")");
    return 1;
  }
  rt::ExecutiveConfig ec_cfg;
  ec_cfg.rate_hz = cfg.loop.rate_hz;
  rt::Executive exec(clock, ec_cfg);
  auto app = std::make_unique<rt::FlightApp>();
  rt::AppConfig ac;
  ac.heartbeat_timeout_ns = cfg.mavlink.heartbeat_timeout_ns;
  ac.link_lost_action =
      cfg.mavlink.on_link_lost == LinkLost::kReturn ? rt::LinkLostAction::kReturn : rt::LinkLostAction::kHold;
  if (!app->init(ac, {cycle.get(), link.get(), link.get(), link.get(), &driver, capture_ring.get(), &exec})) {
    say("the flight application could not start");
    return 1;
  }

  rec->telemetry = telemetry.get();
  rec->events = events.get();
  rec->capture_ring = capture_ring.get();
  rec->link_events = link_events.get();
  rec->clock = &clock;
  Recorder* recorder = rec.get();
  rt::NonRtDrainer drainer;
  drainer.add([recorder] { recorder->drain(); });
  // The drainer thread starts before the real-time set-up, so it keeps normal scheduling.
  if (!drainer.start(50'000'000)) {
    say("the drainer thread could not start");
    return 1;
  }

  rt::RtOptions ro;
  ro.lock_memory = cfg.loop.lock_memory;
  ro.fifo_priority = cfg.loop.priority;
  ro.cpu = cfg.loop.cpu;
  for (const rt::SetupStep& s : rt::apply_rt_options(ro)) {
    if (!s.applied) {
      say("warning: " + s.message);
    }
  }
  if (!rt::stop_on_signals(exec)) {
    say(std::string("cannot install the SIGINT / SIGTERM handlers: ") + std::strerror(errno));
    drainer.stop();
    return 1;
  }
  say("flying: mission from " + cfg.mission_source + ", " + std::to_string(cfg.mission.route.count) +
      " landmarks; waiting for the autopilot to hand over control");

  // systemd (Type=notify): READY=1 now that every device is open, WATCHDOG=1 from the loop.
  drivers::systemd::Notifier notifier;
  if (!notifier.open_from_environment(error)) {
    say("warning: systemd notification: " + error);
  }
  SystemdWatchdogTask task(*app, exec, notifier);
  notifier.ready();
  const rt::RunEnd end = exec.run(task);
  notifier.stopping();
  const bool finished = app->finished();
  if (!finished) {
    app->stop_with_hold(clock.now_ns());  // a signal: the last setpoint is a hold
  }
  rt::reset_stop_signals();
  drainer.stop();
  recorder->drain();
  recorder->captures.close();
  if (!recorder->log.close(error)) {
    say("flight log: " + error);
  }
  print_summary(exec, *cycle, *app, *link, *recorder, dev.lidar_rx);
  if (end == rt::RunEnd::kBadConfig) {
    say(std::string("loop: ") + rt::Executive::check(ec_cfg));
    return 1;
  }
  if (finished && cycle->state() == core::MissionState::kAbort) {
    say("mission ended in ABORT");
    return 1;
  }
  say(finished ? "mission done" : "stopped by a signal");
  return 0;
}

}  // namespace saflip::fw
