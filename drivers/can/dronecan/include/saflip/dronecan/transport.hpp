#pragma once
// DroneCAN (UAVCAN v0) transport on classic CAN: the 29-bit identifier, the tail byte and the
// splitting of one transfer into frames (notes/can-dronecan.md section 1). Pure functions: no
// allocation, no I/O, any thread.

#include <cstddef>
#include <cstdint>
#include <span>

#include "saflip/hal/can.hpp"

namespace saflip::drivers::can::dronecan {

inline constexpr std::size_t kMaxTransferPayload = 1023;  // libcanard's limit
inline constexpr std::int64_t kTransferTimeoutNs = 2'000'000'000;
inline constexpr std::uint8_t kPriorityHigh = 8;
inline constexpr std::uint8_t kPriorityMedium = 16;
inline constexpr std::uint8_t kPriorityLow = 24;

enum class FrameKind : std::uint8_t { kMessage, kAnonymous, kService };

/// The fields of a 29-bit DroneCAN identifier.
struct CanId {
  FrameKind kind = FrameKind::kMessage;
  std::uint8_t priority = 0;        // 0 highest .. 31 lowest
  std::uint16_t data_type_id = 0;   // messages: 16 bits; anonymous: low 2 bits; services: 8 bits
  std::uint8_t source_node_id = 0;  // 0 for anonymous
  std::uint8_t dest_node_id = 0;    // services only
  bool request = false;             // services only
};

/// Identifier of a message frame from a node. O(1).
[[nodiscard]] std::uint32_t message_can_id(std::uint8_t priority, std::uint16_t data_type_id,
                                           std::uint8_t source_node_id);
/// Splits a 29-bit identifier. O(1).
[[nodiscard]] CanId parse_can_id(std::uint32_t id);

struct TailByte {
  bool start = false;
  bool end = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  // 0..31
};
[[nodiscard]] std::uint8_t encode_tail(const TailByte& t);
[[nodiscard]] TailByte decode_tail(std::uint8_t b);

/// What identifies one outgoing message transfer.
struct MessageHeader {
  std::uint8_t priority = kPriorityMedium;
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node_id = 0;
  std::uint8_t transfer_id = 0;  // 0..31
};

/// Frames needed for a payload of `len` bytes on classic CAN. O(1).
[[nodiscard]] std::size_t frames_for_payload(std::size_t len);

/// Splits a message payload into classic frames (single frame up to 7 bytes; otherwise the
/// transfer CRC, seeded with `crc_seed`, low byte first, then 7-byte chunks). Returns the number
/// of frames written, or 0 when `out` is too small, the payload exceeds kMaxTransferPayload or a
/// header field is out of range. No allocation; O(len).
[[nodiscard]] std::size_t encode_message_transfer(const MessageHeader& header, std::uint16_t crc_seed,
                                                  std::span<const std::uint8_t> payload, std::span<hal::CanFrame> out);

}  // namespace saflip::drivers::can::dronecan
