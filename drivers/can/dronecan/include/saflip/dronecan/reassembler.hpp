#pragma once
// Receive side of the DroneCAN transport: turns classic CAN frames into complete message
// transfers, with a fixed number of preallocated reassembly slots (one per data type and source
// node in flight). Checks start/end/toggle bits, the transfer ID, the transfer CRC, the 2 s
// timeout and each type's maximum length; everything else is counted by reason and dropped.
//
// Memory: everything lives inside the object (about 5 KiB); accept() and expire() never
// allocate. Thread context: one thread (the one reading the bus); not thread-safe.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "saflip/dronecan/transport.hpp"
#include "saflip/hal/can.hpp"

namespace saflip::drivers::can::dronecan {

/// A data type the receiver accepts.
struct DataTypeInfo {
  std::uint16_t data_type_id = 0;
  std::uint64_t signature = 0;
  std::uint16_t max_payload_bytes = 0;  // the type's maximum serialized size (TAO included)
};

enum class DropReason : std::uint8_t {
  kNotDroneCan,   // 11-bit, remote or FD frame
  kWrongDlc,      // empty frame, or a non-final frame of a multi-frame transfer not 8 bytes
  kUnknownType,   // data type not registered, service or anonymous frame (counted once per start)
  kMissingStart,  // continuation frame without a transfer in progress for its type, node and tid
  kWrongToggle,   // toggle bit out of sequence (a lost or repeated frame)
  kBadCrc,        // transfer CRC mismatch
  kOverlong,      // more bytes than the type's maximum
  kTimeout,       // a started transfer not finished within 2 s
  kAbandoned,     // a started transfer replaced by a new start before it ended
  kNoFreeSlot,    // every reassembly slot busy
  kCount
};
inline constexpr std::size_t kDropReasonCount = static_cast<std::size_t>(DropReason::kCount);
/// Stable snake_case name of a reason, for logs and JSON. O(1), static storage.
[[nodiscard]] const char* drop_reason_name(DropReason r);

/// A complete transfer. `payload` points into the reassembler and stays valid until the next
/// accept() call.
struct RxTransfer {
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node_id = 0;
  std::uint8_t priority = 0;
  std::uint8_t transfer_id = 0;
  std::int64_t t_ns = 0;  // receive time of the first frame
  std::span<const std::uint8_t> payload;
};

class Reassembler {
 public:
  static constexpr std::size_t kMaxTypes = 8;
  static constexpr std::size_t kSlots = 16;
  static constexpr std::size_t kMaxPayload = 256;

  /// Registers a data type (at initialisation). False when the table is full or the type is
  /// larger than kMaxPayload. No allocation.
  bool add_type(const DataTypeInfo& info);

  /// Feeds one received frame. Returns true and fills `out` when it completes a transfer.
  /// O(kSlots + kMaxTypes + frame length); no allocation.
  bool accept(const hal::CanFrame& frame, RxTransfer& out);

  /// Frees slots whose transfer started more than 2 s before `now_ns` (counted as kTimeout).
  /// O(kSlots); no allocation.
  void expire(std::int64_t now_ns);

  [[nodiscard]] std::uint64_t dropped(DropReason r) const { return drops_[static_cast<std::size_t>(r)]; }
  [[nodiscard]] std::uint64_t dropped_total() const;
  [[nodiscard]] std::uint64_t transfers() const { return transfers_; }
  [[nodiscard]] std::size_t slots_in_use() const;

 private:
  struct Slot {
    bool active = false;
    std::uint16_t data_type_id = 0;
    std::uint8_t source_node_id = 0;
    std::uint8_t priority = 0;
    std::uint8_t transfer_id = 0;
    bool next_toggle = false;
    std::uint16_t crc = 0;  // transmitted transfer CRC
    std::uint16_t crc_seed = 0;
    std::uint16_t max_len = 0;
    std::uint16_t len = 0;
    std::int64_t t_first_ns = 0;
    std::array<std::uint8_t, kMaxPayload> buf{};
  };

  void drop(DropReason r) { ++drops_[static_cast<std::size_t>(r)]; }
  const DataTypeInfo* find_type(std::uint16_t id) const;
  Slot* find_slot(std::uint16_t type_id, std::uint8_t node);
  Slot* free_slot(std::int64_t now_ns);

  std::array<DataTypeInfo, kMaxTypes> types_{};
  std::array<std::uint16_t, kMaxTypes> seeds_{};
  std::size_t n_types_ = 0;
  std::array<Slot, kSlots> slots_{};
  std::array<std::uint8_t, 8> single_{};  // payload of the last single-frame transfer
  std::array<std::uint64_t, kDropReasonCount> drops_{};
  std::uint64_t transfers_ = 0;
};

}  // namespace saflip::drivers::can::dronecan
