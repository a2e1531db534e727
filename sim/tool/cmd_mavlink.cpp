// `saflip mavlink dump --udp PORT [--json]`: what an integrator runs first when the autopilot link
// misbehaves. Listens on a UDP port, parses every datagram with the firmware's MAVLink 2 codec and
// prints one line (or one JSON object) per frame received (msgid, name, sysid, compid, seq, every
// field) and per frame dropped (with its reason); at the end, the counters: drops by reason,
// garbage bytes and sequence gaps per peer. Host tool code: may allocate; every error reaching
// the user is a message naming the flag, and an exit code (commands.hpp).
#include <poll.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "saflip/mavlink/fields.hpp"
#include "saflip/mavlink/frame.hpp"
#include "saflip/net/udp_receiver.hpp"

namespace saflip::tool {
namespace mv = drivers::mavlink;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*sig*/) {
  g_stop = 1;
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct DumpOptions {
  std::uint16_t port = 0;
  std::string bind = "0.0.0.0";
  bool json = false;
  std::uint64_t count = 0;    // 0: unlimited
  double stop_after_s = 0.0;  // 0: until a signal
  std::string key_hex;        // empty: signed frames are dropped as signed_no_key
};

// One field as JSON: floats as numbers ("NaN" / "Infinity" as strings, as JSON has none),
// STATUSTEXT's text as a string, arrays as arrays.
json value(float v) {
  if (std::isnan(v)) {
    return "NaN";
  }
  if (std::isinf(v)) {
    return v > 0 ? "Infinity" : "-Infinity";
  }
  return static_cast<double>(v);
}
template <typename T>
requires std::is_integral_v<T> json value(T v) {
  return v;
}
json value(const std::array<char, mv::StatusText::kTextBytes>& v) {
  return std::string(v.data(), strnlen(v.data(), v.size()));
}
template <std::size_t N>
json value(const std::array<float, N>& v) {
  json a = json::array();
  for (const float x : v) {
    a.push_back(value(x));
  }
  return a;
}

std::string address(std::uint32_t ip, std::uint16_t port) {
  return std::to_string(ip >> 24U) + "." + std::to_string((ip >> 16U) & 255U) + "." +
         std::to_string((ip >> 8U) & 255U) + "." + std::to_string(ip & 255U) + ":" + std::to_string(port);
}

json frame_json(const mv::Frame& f, const hal::Datagram& d) {
  json fields = json::object();
  mv::visit_frame(f, [&fields](const auto& m) {
    mv::for_each_field(m, [&fields](const char* name, const auto& v) { fields[name] = value(v); });
  });
  json j = {{"t_ns", d.t_ns},       {"src", address(d.src_ip, d.src_port)},
            {"msgid", f.msgid},     {"name", f.info->name},
            {"sysid", f.sysid},     {"compid", f.compid},
            {"seq", f.seq},         {"len", f.len},
            {"signed", f.is_signed}};
  j["fields"] = fields;
  return j;
}

json drop_json(const mv::DropInfo& why, const hal::Datagram& d) {
  const mv::MessageInfo* info = mv::message_info(why.msgid);
  return {{"t_ns", d.t_ns},
          {"src", address(d.src_ip, d.src_port)},
          {"drop", mv::drop_reason_name(why.reason)},
          {"magic", why.magic},
          {"msgid", why.msgid},
          {"name", info != nullptr ? info->name : ""},
          {"sysid", why.sysid},
          {"compid", why.compid},
          {"seq", why.seq},
          {"len", why.len}};
}

void print(const json& j, bool as_json) {
  if (as_json) {
    std::cout << j.dump() << "\n";
  } else if (j.contains("drop")) {
    std::cout << j["t_ns"] << " " << j["src"].get<std::string>() << " DROP " << j["drop"].get<std::string>()
              << " msgid=" << j["msgid"] << " sysid=" << j["sysid"] << " compid=" << j["compid"] << " seq=" << j["seq"]
              << " len=" << j["len"] << "\n";
  } else {
    std::cout << j["t_ns"] << " " << j["src"].get<std::string>() << " " << j["name"].get<std::string>() << "("
              << j["msgid"] << ") sysid=" << j["sysid"] << " compid=" << j["compid"] << " seq=" << j["seq"]
              << (j["signed"].get<bool>() ? " signed" : "");
    for (const auto& [name, v] : j["fields"].items()) {
      std::cout << " " << name << "=" << (v.is_string() ? v.get<std::string>() : v.dump());
    }
    std::cout << "\n";
  }
  std::cout.flush();
}

json summary(const mv::Parser& p, const drivers::net::UdpCounters& u) {
  const mv::ParserCounters& c = p.counters();
  json dropped = json::object();
  for (std::size_t i = 0; i < mv::kDropReasonCount; ++i) {
    dropped[mv::drop_reason_name(static_cast<mv::DropReason>(i))] = c.dropped[i];
  }
  json peers = json::array();
  for (const mv::PeerSequence& s : p.peers()) {
    peers.push_back({{"sysid", s.sysid}, {"compid", s.compid}, {"frames", s.frames}, {"lost", s.lost}});
  }
  return {
      {"frames", c.frames}, {"dropped", dropped},       {"garbage_bytes", c.garbage_bytes},  {"seq_lost", c.seq_lost},
      {"peers", peers},     {"datagrams", u.datagrams}, {"kernel_dropped", u.kernel_dropped}};
}

std::optional<mv::SigningKey> parse_key(const std::string& hex) {
  if (hex.size() != 64) {
    return std::nullopt;
  }
  mv::SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) {
    const std::string byte = hex.substr(2 * i, 2);
    if (byte.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
      return std::nullopt;
    }
    k[i] = static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16));
  }
  return k;
}

int run_dump(const DumpOptions& opt) {
  mv::Parser parser;
  if (!opt.key_hex.empty()) {
    const auto key = parse_key(opt.key_hex);
    if (!key) {
      std::cerr << "saflip mavlink dump: --key: expected 64 hex digits (the 32-byte signing key), got \"" << opt.key_hex
                << "\"\n";
      return kExitBadInput;
    }
    parser.set_signing_key(*key);
  }
  drivers::net::UdpConfig cfg;
  cfg.bind_address = opt.bind;
  cfg.port = opt.port;
  cfg.max_datagram_bytes = 2048;
  cfg.receive_buffer_bytes = 1024 * 1024;
  cfg.force_receive_buffer = false;
  drivers::net::UdpReceiver rx;
  std::string err;
  std::uint32_t ip = 0;
  if (!drivers::net::parse_ipv4(opt.bind, ip)) {
    std::cerr << "saflip mavlink dump: --bind: '" << opt.bind << "' is not an IPv4 address\n";
    return kExitBadInput;
  }
  if (!rx.open(cfg, err)) {
    std::cerr << "saflip mavlink dump: --udp " << opt.port << " --bind " << opt.bind << ": " << err << "\n";
    return kExitBadInput;
  }
  g_stop = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cerr << "saflip mavlink dump: listening on " << opt.bind << ":" << rx.local_port() << std::endl;
  const std::int64_t t_end = opt.stop_after_s > 0 ? mono_ns() + static_cast<std::int64_t>(opt.stop_after_s * 1e9) : 0;
  std::uint64_t printed = 0;
  const auto more = [&] { return opt.count == 0 || printed < opt.count; };
  mv::Frame frame;
  while (g_stop == 0 && (t_end == 0 || mono_ns() < t_end) && more()) {
    pollfd p{rx.fd(), POLLIN, 0};
    (void)::poll(&p, 1, 50);
    const int n = rx.receive();
    for (int i = 0; i < n && more(); ++i) {
      const hal::Datagram d = rx.datagram(static_cast<std::size_t>(i));
      std::span<const std::uint8_t> bytes = d.payload;
      mv::ParseEvent ev{};
      while (more() && (ev = parser.parse(bytes, frame)) != mv::ParseEvent::kNeedMore) {
        print(ev == mv::ParseEvent::kFrame ? frame_json(frame, d) : drop_json(parser.last_drop(), d), opt.json);
        ++printed;
      }
      if (more() && parser.end_of_datagram()) {
        print(drop_json(parser.last_drop(), d), opt.json);
        ++printed;
      }
      parser.reset();  // a datagram cut short by --count does not leak into the next one
    }
  }
  const json s = summary(parser, rx.counters());
  if (opt.json) {
    std::cerr << json{{"summary", s}}.dump() << "\n";
  } else {
    std::cerr << "saflip mavlink dump: " << s.dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_mavlink_command(CLI::App& app, int& exit_code) {
  auto* mavlink = app.add_subcommand("mavlink", "MAVLink 2 tools (dump the autopilot link)");
  mavlink->require_subcommand(1);
  auto opt = std::make_shared<DumpOptions>();
  auto* cmd = mavlink->add_subcommand(
      "dump", "Decode MAVLink 2 on a UDP port: one line per frame (every field) and per drop (its reason)");
  cmd->add_option("--udp", opt->port, "UDP port to listen on (0: any free port, printed on stderr)")->required();
  cmd->add_option("--bind", opt->bind, "Local IPv4 address to bind (default 0.0.0.0)");
  cmd->add_flag("--json", opt->json, "One JSON object per line (msgid, name, sysid, compid, seq, fields; or drop)");
  cmd->add_option("--count", opt->count, "Stop after N lines (frames and drops)")->check(CLI::PositiveNumber);
  cmd->add_option("--stop-after", opt->stop_after_s, "Stop after S seconds (default: run until SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--key", opt->key_hex, "Signing key, 64 hex digits: verify signed frames (else they are dropped)");
  cmd->callback([opt, &exit_code] { exit_code = run_dump(*opt); });
}

}  // namespace saflip::tool
