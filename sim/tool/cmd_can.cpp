// `saflip can`: registers the DroneCAN sub-commands and holds what they share.
#include "cmd_can.hpp"

#include <poll.h>

#include <csignal>
#include <cstring>
#include <ctime>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "saflip/dronecan/crc.hpp"

namespace saflip::tool {

void add_can_command(CLI::App& app, int& exit_code) {
  auto* can = app.add_subcommand("can", "DroneCAN tools on a SocketCAN interface (simulated IMU, dump, send)");
  can->require_subcommand(1);
  can::add_sim_imu_command(*can, exit_code);
  can::add_dump_command(*can, exit_code);
  can::add_send_command(*can, exit_code);
}

}  // namespace saflip::tool

namespace saflip::tool::can {
namespace dc = drivers::can::dronecan;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*sig*/) {
  g_stop = 1;
}

template <std::size_t N>
json floats(const std::array<float, N>& v, std::size_t n = N) {
  json a = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    a.push_back(static_cast<double>(v[i]));
  }
  return a;
}

json cov(const dc::AhrsSolution::Covariance& c) {
  return floats(c.values, c.len);
}

// Reads `key` of `obj` as T, or throws naming the key and what was expected.
template <typename T>
T get(const json& obj, const char* key, const char* expected) {
  if (!obj.is_object() || !obj.contains(key)) {
    throw std::invalid_argument(std::string("missing key \"") + key + "\" (" + expected + ")");
  }
  try {
    return obj.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(std::string("key \"") + key + "\": expected " + expected);
  }
}

template <std::size_t N>
std::size_t get_floats(const json& obj, const char* key, std::array<float, N>& out, bool exact) {
  const auto v = get<std::vector<double>>(obj, key, "an array of numbers");
  if ((exact && v.size() != N) || v.size() > N) {
    throw std::invalid_argument(std::string("key \"") + key + "\": expected " + (exact ? "exactly " : "at most ") +
                                std::to_string(N) + " numbers, got " + std::to_string(v.size()));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    out[i] = static_cast<float>(v[i]);
  }
  return v.size();
}

std::uint64_t get_usec(const json& fields) {
  const json ts = fields.contains("timestamp") ? fields.at("timestamp") : json::object({{"usec", 0}});
  return get<std::uint64_t>(ts, "usec", "timestamp.usec, an unsigned integer");
}

template <typename T>
T get_uint(const json& obj, const char* key, std::uint64_t max) {
  const auto v = get<std::uint64_t>(obj, key, "an unsigned integer");
  if (v > max) {
    throw std::invalid_argument(std::string("key \"") + key + "\": expected at most " + std::to_string(max));
  }
  return static_cast<T>(v);
}

}  // namespace

bool open_bus(drivers::can::SocketCan& bus, const std::string& iface, const char* cmd) {
  const drivers::can::OpenResult r = bus.open(iface);
  if (r != drivers::can::OpenResult::kOk) {
    std::cerr << "saflip can " << cmd << ": --iface " << iface << ": " << drivers::can::open_result_name(r) << " ("
              << std::strerror(bus.last_errno()) << ")\n";
    return false;
  }
  return true;
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void install_stop_handlers() {
  g_stop = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stop_requested() {
  return g_stop != 0;
}

void wait_socket(const drivers::can::SocketCan& bus, int timeout_ms, bool out) {
  if (bus.fd() < 0) {
    timespec ts{0, static_cast<long>(timeout_ms) * 1'000'000};
    nanosleep(&ts, nullptr);
    return;
  }
  pollfd p{bus.fd(), static_cast<short>(out ? POLLOUT : POLLIN), 0};
  (void)::poll(&p, 1, timeout_ms);
}

std::optional<std::string> type_name(std::uint16_t id) {
  switch (id) {
    case dc::NodeStatus::kId:
      return "uavcan.protocol.NodeStatus";
    case dc::RawImu::kId:
      return "uavcan.equipment.ahrs.RawIMU";
    case dc::AhrsSolution::kId:
      return "uavcan.equipment.ahrs.Solution";
    default:
      return std::nullopt;
  }
}

std::optional<json> transfer_to_json(const dc::RxTransfer& t) {
  json fields;
  if (t.data_type_id == dc::NodeStatus::kId) {
    dc::NodeStatus m;
    if (!dc::decode(t.payload, m)) {
      return std::nullopt;
    }
    fields = {{"uptime_sec", m.uptime_sec},
              {"health", m.health},
              {"mode", m.mode},
              {"sub_mode", m.sub_mode},
              {"vendor_specific_status_code", m.vendor_specific_status_code}};
  } else if (t.data_type_id == dc::RawImu::kId) {
    dc::RawImu m;
    if (!dc::decode(t.payload, m)) {
      return std::nullopt;
    }
    fields = {{"timestamp", {{"usec", m.timestamp_usec}}},
              {"integration_interval", static_cast<double>(m.integration_interval)},
              {"rate_gyro_latest", floats(m.rate_gyro_latest)},
              {"rate_gyro_integral", floats(m.rate_gyro_integral)},
              {"accelerometer_latest", floats(m.accelerometer_latest)},
              {"accelerometer_integral", floats(m.accelerometer_integral)},
              {"covariance", floats(m.covariance, m.covariance_len)}};
  } else if (t.data_type_id == dc::AhrsSolution::kId) {
    dc::AhrsSolution m;
    if (!dc::decode(t.payload, m)) {
      return std::nullopt;
    }
    fields = {{"timestamp", {{"usec", m.timestamp_usec}}},
              {"orientation_xyzw", floats(m.orientation_xyzw)},
              {"orientation_covariance", cov(m.orientation_covariance)},
              {"angular_velocity", floats(m.angular_velocity)},
              {"angular_velocity_covariance", cov(m.angular_velocity_covariance)},
              {"linear_acceleration", floats(m.linear_acceleration)},
              {"linear_acceleration_covariance", cov(m.linear_acceleration_covariance)}};
  } else {
    return std::nullopt;
  }
  return json{{"type", *type_name(t.data_type_id)},
              {"data_type_id", t.data_type_id},
              {"source_node_id", t.source_node_id},
              {"transfer_id", t.transfer_id},
              {"priority", t.priority},
              {"t_ns", t.t_ns},
              {"fields", fields}};
}

std::size_t encode_fields(const std::string& type, const json& f, std::uint8_t* payload, std::size_t capacity,
                          std::uint16_t& data_type_id, std::uint16_t& crc_seed) {
  const std::span<std::uint8_t> out(payload, capacity);
  std::size_t len = 0;
  if (type == "uavcan.protocol.NodeStatus") {
    dc::NodeStatus m;
    m.uptime_sec = get_uint<std::uint32_t>(f, "uptime_sec", 0xFFFFFFFFU);
    m.health = get_uint<std::uint8_t>(f, "health", 3);
    m.mode = get_uint<std::uint8_t>(f, "mode", 7);
    m.sub_mode = get_uint<std::uint8_t>(f, "sub_mode", 7);
    m.vendor_specific_status_code = get_uint<std::uint16_t>(f, "vendor_specific_status_code", 0xFFFF);
    len = dc::encode(m, out);
    data_type_id = dc::NodeStatus::kId;
    crc_seed = dc::crc_seed(dc::NodeStatus::kSignature);
  } else if (type == "uavcan.equipment.ahrs.RawIMU") {
    dc::RawImu m;
    m.timestamp_usec = get_usec(f);
    m.integration_interval = static_cast<float>(get<double>(f, "integration_interval", "a number"));
    get_floats(f, "rate_gyro_latest", m.rate_gyro_latest, true);
    get_floats(f, "rate_gyro_integral", m.rate_gyro_integral, true);
    get_floats(f, "accelerometer_latest", m.accelerometer_latest, true);
    get_floats(f, "accelerometer_integral", m.accelerometer_integral, true);
    m.covariance_len =
        f.contains("covariance") ? static_cast<std::uint8_t>(get_floats(f, "covariance", m.covariance, false)) : 0;
    len = dc::encode(m, out);
    data_type_id = dc::RawImu::kId;
    crc_seed = dc::crc_seed(dc::RawImu::kSignature);
  } else if (type == "uavcan.equipment.ahrs.Solution") {
    dc::AhrsSolution m;
    m.timestamp_usec = get_usec(f);
    get_floats(f, "orientation_xyzw", m.orientation_xyzw, true);
    get_floats(f, "angular_velocity", m.angular_velocity, true);
    get_floats(f, "linear_acceleration", m.linear_acceleration, true);
    const auto get_cov = [&f](const char* key, dc::AhrsSolution::Covariance& c) {
      c.len = f.contains(key) ? static_cast<std::uint8_t>(get_floats(f, key, c.values, false)) : 0;
    };
    get_cov("orientation_covariance", m.orientation_covariance);
    get_cov("angular_velocity_covariance", m.angular_velocity_covariance);
    get_cov("linear_acceleration_covariance", m.linear_acceleration_covariance);
    len = dc::encode(m, out);
    data_type_id = dc::AhrsSolution::kId;
    crc_seed = dc::crc_seed(dc::AhrsSolution::kSignature);
  } else {
    throw std::invalid_argument("key \"type\": unknown type \"" + type +
                                "\" (expected uavcan.protocol.NodeStatus, uavcan.equipment.ahrs.RawIMU or "
                                "uavcan.equipment.ahrs.Solution)");
  }
  if (len == 0) {
    throw std::invalid_argument("fields do not encode as " + type);
  }
  return len;
}

}  // namespace saflip::tool::can
