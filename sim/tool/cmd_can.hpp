#pragma once
// `saflip can ...`: DroneCAN tools on a SocketCAN interface (DESIGN 1, 7). Shared helpers for
// the sub-commands in cmd_can_*.cpp. Host tool code: may allocate and throw internally, but every
// error reaching the user is a message and an exit code.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/reassembler.hpp"
#include "saflip/socketcan/socketcan.hpp"

namespace saflip::tool::can {

void add_sim_imu_command(CLI::App& can, int& exit_code);
void add_dump_command(CLI::App& can, int& exit_code);
void add_send_command(CLI::App& can, int& exit_code);

/// Opens `iface`; on failure prints "saflip can <cmd>: --iface <name>: <why>" and returns false.
bool open_bus(drivers::can::SocketCan& bus, const std::string& iface, const char* cmd);

/// CLOCK_MONOTONIC in ns.
std::int64_t mono_ns();

/// Installs SIGINT/SIGTERM handlers that set the flag stop_requested() reads.
void install_stop_handlers();
bool stop_requested();

/// Waits up to `timeout_ms` for the bus socket to become readable (or writable with `out`).
void wait_socket(const drivers::can::SocketCan& bus, int timeout_ms, bool out = false);

/// DSDL full name of a data type id saflip knows, or nullopt.
std::optional<std::string> type_name(std::uint16_t data_type_id);

/// Decodes a transfer of a known type into {"type", "data_type_id", "source_node_id",
/// "transfer_id", "priority", "t_ns", "fields"}; nullopt when the payload does not decode.
std::optional<nlohmann::json> transfer_to_json(const drivers::can::dronecan::RxTransfer& t);

/// Encodes the "fields" of a message of type `type` into `payload`; returns the payload length
/// and fills data_type_id and crc_seed, or throws std::invalid_argument naming the bad key.
std::size_t encode_fields(const std::string& type, const nlohmann::json& fields, std::uint8_t* payload,
                          std::size_t capacity, std::uint16_t& data_type_id, std::uint16_t& crc_seed);

}  // namespace saflip::tool::can
