// `saflip can send --iface IFACE --file FILE`: encodes DroneCAN messages given as JSON lines (the
// schema `saflip can dump --json` prints) with saflip's codec and transmits them in order.
#include <array>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "cmd_can.hpp"
#include "commands.hpp"
#include "saflip/dronecan/transport.hpp"

namespace saflip::tool::can {
namespace dc = drivers::can::dronecan;
using nlohmann::json;

namespace {

struct SendOptions {
  std::string iface;
  std::string file;
};

struct Transfer {
  std::vector<hal::CanFrame> frames;
};

// Parses and encodes every line first, so a bad file sends nothing.
bool load(const std::string& path, std::vector<Transfer>& out) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "saflip can send: --file " << path << ": cannot open\n";
    return false;
  }
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    try {
      const json j = json::parse(line);
      for (const char* key : {"type", "source_node_id", "priority", "transfer_id", "fields"}) {
        if (!j.is_object() || !j.contains(key)) {
          throw std::invalid_argument(std::string("missing key \"") + key +
                                      "\" (expected type, source_node_id, priority, transfer_id, fields)");
        }
      }
      const auto type = j.at("type").get<std::string>();
      std::array<std::uint8_t, dc::kMaxTransferPayload> payload{};
      std::uint16_t id = 0;
      std::uint16_t seed = 0;
      const std::size_t len = encode_fields(type, j.at("fields"), payload.data(), payload.size(), id, seed);
      const dc::MessageHeader h{j.at("priority").get<std::uint8_t>(), id, j.at("source_node_id").get<std::uint8_t>(),
                                j.at("transfer_id").get<std::uint8_t>()};
      Transfer t;
      t.frames.resize(dc::frames_for_payload(len));
      if (dc::encode_message_transfer(h, seed, std::span(payload.data(), len), t.frames) == 0) {
        throw std::invalid_argument("priority (0..31), source_node_id (1..127) or transfer_id (0..31) out of range");
      }
      out.push_back(std::move(t));
    } catch (const std::exception& e) {
      std::cerr << "saflip can send: " << path << ":" << lineno << ": " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

int run_send(const SendOptions& opt) {
  std::vector<Transfer> transfers;
  if (!load(opt.file, transfers)) {
    return kExitBadInput;
  }
  drivers::can::SocketCanConfig cfg;
  cfg.want_fd = false;
  drivers::can::SocketCan bus(cfg);
  if (!open_bus(bus, opt.iface, "send")) {
    return kExitBadInput;
  }
  std::size_t frames = 0;
  for (const Transfer& t : transfers) {
    for (const hal::CanFrame& f : t.frames) {
      int rc = 0;
      for (int attempt = 0; attempt < 100 && (rc = bus.send(f)) == 0; ++attempt) {
        wait_socket(bus, 10, true);  // queue full: wait for room, bounded
      }
      if (rc <= 0) {
        std::cerr << "saflip can send: --iface " << opt.iface << ": send failed after " << frames << " frames\n";
        return 1;
      }
      ++frames;
    }
  }
  std::cerr << "saflip can send: " << transfers.size() << " transfers, " << frames << " frames\n";
  return 0;
}

}  // namespace

void add_send_command(CLI::App& can, int& exit_code) {
  auto opt = std::make_shared<SendOptions>();
  auto* cmd = can.add_subcommand("send", "Encode DroneCAN messages from JSON lines and transmit them");
  cmd->add_option("--iface", opt->iface, "SocketCAN interface, e.g. vcan0")->required();
  cmd->add_option(
         "--file", opt->file,
         "JSON lines: {type, source_node_id, priority, transfer_id, fields} as `saflip can dump --json` prints")
      ->required();
  cmd->callback([opt, &exit_code] { exit_code = run_send(*opt); });
}

}  // namespace saflip::tool::can
