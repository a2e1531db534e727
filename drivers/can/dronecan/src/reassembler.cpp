#include "saflip/dronecan/reassembler.hpp"

#include <algorithm>

#include "saflip/dronecan/crc.hpp"

namespace saflip::drivers::can::dronecan {

const char* drop_reason_name(DropReason r) {
  switch (r) {
    case DropReason::kNotDroneCan:
      return "not_dronecan";
    case DropReason::kWrongDlc:
      return "wrong_dlc";
    case DropReason::kUnknownType:
      return "unknown_type";
    case DropReason::kMissingStart:
      return "missing_start";
    case DropReason::kWrongToggle:
      return "wrong_toggle";
    case DropReason::kBadCrc:
      return "bad_crc";
    case DropReason::kOverlong:
      return "overlong";
    case DropReason::kTimeout:
      return "timeout";
    case DropReason::kAbandoned:
      return "abandoned";
    case DropReason::kNoFreeSlot:
      return "no_free_slot";
    case DropReason::kCount:
      break;
  }
  return "unknown";
}

bool Reassembler::add_type(const DataTypeInfo& info) {
  if (n_types_ >= kMaxTypes || info.max_payload_bytes > kMaxPayload || find_type(info.data_type_id) != nullptr) {
    return false;
  }
  types_[n_types_] = info;
  seeds_[n_types_] = crc_seed(info.signature);
  ++n_types_;
  return true;
}

const DataTypeInfo* Reassembler::find_type(std::uint16_t id) const {
  for (std::size_t i = 0; i < n_types_; ++i) {
    if (types_[i].data_type_id == id) {
      return &types_[i];
    }
  }
  return nullptr;
}

Reassembler::Slot* Reassembler::find_slot(std::uint16_t type_id, std::uint8_t node) {
  for (Slot& s : slots_) {
    if (s.active && s.data_type_id == type_id && s.source_node_id == node) {
      return &s;
    }
  }
  return nullptr;
}

Reassembler::Slot* Reassembler::free_slot(std::int64_t now_ns) {
  expire(now_ns);
  for (Slot& s : slots_) {
    if (!s.active) {
      return &s;
    }
  }
  return nullptr;
}

void Reassembler::expire(std::int64_t now_ns) {
  for (Slot& s : slots_) {
    if (s.active && now_ns - s.t_first_ns > kTransferTimeoutNs) {
      s.active = false;
      drop(DropReason::kTimeout);
    }
  }
}

std::uint64_t Reassembler::dropped_total() const {
  std::uint64_t n = 0;
  for (const std::uint64_t d : drops_) {
    n += d;
  }
  return n;
}

std::size_t Reassembler::slots_in_use() const {
  return static_cast<std::size_t>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.active; }));
}

bool Reassembler::accept(const hal::CanFrame& frame, RxTransfer& out) {
  if (!frame.extended || frame.rtr || frame.fd) {
    drop(DropReason::kNotDroneCan);
    return false;
  }
  if (frame.len == 0 || frame.len > hal::CanFrame::kMaxClassicLen) {
    drop(DropReason::kWrongDlc);
    return false;
  }
  const CanId id = parse_can_id(frame.id);
  const TailByte tail = decode_tail(frame.data[frame.len - 1U]);
  const std::size_t n_data = frame.len - 1U;
  const DataTypeInfo* type = id.kind == FrameKind::kMessage ? find_type(id.data_type_id) : nullptr;
  if (type == nullptr) {
    if (tail.start) {
      drop(DropReason::kUnknownType);
    }
    return false;
  }
  const std::size_t type_index = static_cast<std::size_t>(type - types_.data());
  Slot* slot = find_slot(id.data_type_id, id.source_node_id);
  if (slot != nullptr && frame.t_ns - slot->t_first_ns > kTransferTimeoutNs) {
    slot->active = false;
    slot = nullptr;
    drop(DropReason::kTimeout);
  }

  if (tail.start) {
    if (slot != nullptr) {
      // A new start while a transfer is open: the old one lost its end. Restart in place.
      slot->active = false;
      drop(DropReason::kAbandoned);
    }
    if (tail.toggle) {
      drop(DropReason::kWrongToggle);
      return false;
    }
    if (tail.end) {
      if (n_data > type->max_payload_bytes) {
        drop(DropReason::kOverlong);
        return false;
      }
      std::copy_n(frame.data.begin(), n_data, single_.begin());
      out = RxTransfer{id.data_type_id,  id.source_node_id, id.priority,
                       tail.transfer_id, frame.t_ns,        std::span<const std::uint8_t>(single_.data(), n_data)};
      ++transfers_;
      return true;
    }
    if (frame.len != hal::CanFrame::kMaxClassicLen) {
      drop(DropReason::kWrongDlc);
      return false;
    }
    Slot* s = slot != nullptr ? slot : free_slot(frame.t_ns);
    if (s == nullptr) {
      drop(DropReason::kNoFreeSlot);
      return false;
    }
    s->active = true;
    s->data_type_id = id.data_type_id;
    s->source_node_id = id.source_node_id;
    s->priority = id.priority;
    s->transfer_id = tail.transfer_id;
    s->next_toggle = true;
    s->crc = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8U));
    s->crc_seed = seeds_[type_index];
    s->max_len = type->max_payload_bytes;
    s->len = static_cast<std::uint16_t>(n_data - 2);
    s->t_first_ns = frame.t_ns;
    std::copy_n(frame.data.begin() + 2, n_data - 2, s->buf.begin());
    return false;
  }

  if (slot == nullptr || slot->transfer_id != tail.transfer_id) {
    drop(DropReason::kMissingStart);
    return false;
  }
  if (tail.toggle != slot->next_toggle) {
    slot->active = false;
    drop(DropReason::kWrongToggle);
    return false;
  }
  if (!tail.end && frame.len != hal::CanFrame::kMaxClassicLen) {
    slot->active = false;
    drop(DropReason::kWrongDlc);
    return false;
  }
  if (slot->len + n_data > slot->max_len) {
    slot->active = false;
    drop(DropReason::kOverlong);
    return false;
  }
  std::copy_n(frame.data.begin(), n_data, slot->buf.begin() + slot->len);
  slot->len = static_cast<std::uint16_t>(slot->len + n_data);
  slot->next_toggle = !slot->next_toggle;
  if (!tail.end) {
    return false;
  }
  slot->active = false;
  const std::span<const std::uint8_t> payload(slot->buf.data(), slot->len);
  if (crc16_add(slot->crc_seed, payload) != slot->crc) {
    drop(DropReason::kBadCrc);
    return false;
  }
  out = RxTransfer{slot->data_type_id, slot->source_node_id, slot->priority,
                   slot->transfer_id,  slot->t_first_ns,     payload};
  ++transfers_;
  return true;
}

}  // namespace saflip::drivers::can::dronecan
