// `saflip can dump --iface IFACE [--json]`: decodes DroneCAN traffic, one line per transfer, and
// reports dropped transfers by reason when it stops.
#include <array>
#include <iostream>

#include "cmd_can.hpp"
#include "commands.hpp"

namespace saflip::tool::can {
namespace dc = drivers::can::dronecan;
using nlohmann::json;

namespace {

struct DumpOptions {
  std::string iface;
  bool json = false;
  double stop_after_s = 0.0;  // 0: until a signal
  std::uint64_t count = 0;    // 0: unlimited
};

void print_summary(const dc::Reassembler& rx, std::uint64_t decode_failed, const hal::CanBusHealth& h, bool as_json) {
  json dropped = json::object();
  for (std::size_t i = 0; i < dc::kDropReasonCount; ++i) {
    dropped[dc::drop_reason_name(static_cast<dc::DropReason>(i))] = rx.dropped(static_cast<dc::DropReason>(i));
  }
  dropped["decode_failed"] = decode_failed;
  const json summary = {{"transfers", rx.transfers()},
                        {"dropped", dropped},
                        {"kernel_dropped", h.rx_kernel_dropped},
                        {"frames", h.rx_frames}};
  if (as_json) {
    std::cerr << json{{"summary", summary}}.dump() << "\n";
  } else {
    std::cerr << "saflip can dump: " << summary.dump() << "\n";
  }
}

int run_dump(const DumpOptions& opt) {
  drivers::can::SocketCanConfig cfg;
  cfg.want_fd = false;  // DroneCAN framing here is classic CAN
  drivers::can::SocketCan bus(cfg);
  if (!open_bus(bus, opt.iface, "dump")) {
    return kExitBadInput;
  }
  dc::Reassembler rx;
  (void)rx.add_type(dc::type_info<dc::NodeStatus>());
  (void)rx.add_type(dc::type_info<dc::RawImu>());
  (void)rx.add_type(dc::type_info<dc::AhrsSolution>());
  install_stop_handlers();
  std::cerr << "saflip can dump: listening on " << opt.iface << std::endl;
  const std::int64_t t_end = opt.stop_after_s > 0 ? mono_ns() + static_cast<std::int64_t>(opt.stop_after_s * 1e9) : 0;
  std::array<hal::CanFrame, 32> frames{};
  std::uint64_t printed = 0;
  std::uint64_t decode_failed = 0;
  while (!stop_requested() && (t_end == 0 || mono_ns() < t_end) && (opt.count == 0 || printed < opt.count)) {
    wait_socket(bus, 50);
    const int n = bus.receive(frames);
    for (int i = 0; i < n && (opt.count == 0 || printed < opt.count); ++i) {
      dc::RxTransfer t;
      if (!rx.accept(frames[static_cast<std::size_t>(i)], t)) {
        continue;
      }
      const auto j = transfer_to_json(t);
      if (!j) {
        ++decode_failed;
        continue;
      }
      if (opt.json) {
        std::cout << j->dump() << "\n";
      } else {
        std::cout << (*j)["t_ns"] << " " << (*j)["type"].get<std::string>() << " src=" << (*j)["source_node_id"]
                  << " tid=" << (*j)["transfer_id"] << " prio=" << (*j)["priority"] << " " << (*j)["fields"].dump()
                  << "\n";
      }
      std::cout.flush();
      ++printed;
    }
    rx.expire(mono_ns());
  }
  print_summary(rx, decode_failed, bus.health(), opt.json);
  return 0;
}

}  // namespace

void add_dump_command(CLI::App& can, int& exit_code) {
  auto opt = std::make_shared<DumpOptions>();
  auto* cmd = can.add_subcommand("dump", "Decode DroneCAN traffic: one line per transfer, drops by reason at the end");
  cmd->add_option("--iface", opt->iface, "SocketCAN interface, e.g. vcan0")->required();
  cmd->add_flag("--json", opt->json, "One JSON object per line (type, source_node_id, transfer_id, t_ns, fields)");
  cmd->add_option("--stop-after", opt->stop_after_s, "Stop after S seconds (default: run until SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--count", opt->count, "Stop after N decoded transfers")->check(CLI::PositiveNumber);
  cmd->callback([opt, &exit_code] { exit_code = run_dump(*opt); });
}

}  // namespace saflip::tool::can
