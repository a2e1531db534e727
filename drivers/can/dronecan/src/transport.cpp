#include "saflip/dronecan/transport.hpp"

#include <algorithm>

#include "saflip/dronecan/crc.hpp"

namespace saflip::drivers::can::dronecan {

std::uint32_t message_can_id(std::uint8_t priority, std::uint16_t data_type_id, std::uint8_t source_node_id) {
  return (static_cast<std::uint32_t>(priority & 0x1FU) << 24U) | (static_cast<std::uint32_t>(data_type_id) << 8U) |
         (source_node_id & 0x7FU);
}

CanId parse_can_id(std::uint32_t id) {
  CanId out;
  out.priority = static_cast<std::uint8_t>((id >> 24U) & 0x1FU);
  out.source_node_id = static_cast<std::uint8_t>(id & 0x7FU);
  if ((id & 0x80U) != 0) {
    out.kind = FrameKind::kService;
    out.data_type_id = static_cast<std::uint16_t>((id >> 16U) & 0xFFU);
    out.request = ((id >> 15U) & 1U) != 0;
    out.dest_node_id = static_cast<std::uint8_t>((id >> 8U) & 0x7FU);
  } else if (out.source_node_id == 0) {
    out.kind = FrameKind::kAnonymous;
    out.data_type_id = static_cast<std::uint16_t>((id >> 8U) & 0x3U);
  } else {
    out.kind = FrameKind::kMessage;
    out.data_type_id = static_cast<std::uint16_t>((id >> 8U) & 0xFFFFU);
  }
  return out;
}

std::uint8_t encode_tail(const TailByte& t) {
  return static_cast<std::uint8_t>((t.start ? 0x80U : 0U) | (t.end ? 0x40U : 0U) | (t.toggle ? 0x20U : 0U) |
                                   (t.transfer_id & 0x1FU));
}

TailByte decode_tail(std::uint8_t b) {
  return TailByte{(b & 0x80U) != 0, (b & 0x40U) != 0, (b & 0x20U) != 0, static_cast<std::uint8_t>(b & 0x1FU)};
}

std::size_t frames_for_payload(std::size_t len) {
  return len <= 7 ? 1 : (len + 2 + 6) / 7;
}

std::size_t encode_message_transfer(const MessageHeader& header, std::uint16_t crc_seed,
                                    std::span<const std::uint8_t> payload, std::span<hal::CanFrame> out) {
  if (payload.size() > kMaxTransferPayload || header.priority > 31 || header.transfer_id > 31 ||
      header.source_node_id == 0 || header.source_node_id > 127) {
    return 0;
  }
  const std::size_t n_frames = frames_for_payload(payload.size());
  if (out.size() < n_frames) {
    return 0;
  }
  const std::uint32_t id = message_can_id(header.priority, header.data_type_id, header.source_node_id);
  const auto init_frame = [&](hal::CanFrame& f) {
    f = hal::CanFrame{};
    f.id = id;
    f.extended = true;
  };
  if (n_frames == 1) {
    hal::CanFrame& f = out[0];
    init_frame(f);
    std::copy(payload.begin(), payload.end(), f.data.begin());
    f.data[payload.size()] = encode_tail({true, true, false, header.transfer_id});
    f.len = static_cast<std::uint8_t>(payload.size() + 1);
    return 1;
  }
  const std::uint16_t crc = crc16_add(crc_seed, payload);
  // The CRC is the first two bytes of the byte stream that gets cut into 7-byte chunks.
  const auto stream_byte = [&](std::size_t i) -> std::uint8_t {
    if (i == 0) {
      return static_cast<std::uint8_t>(crc & 0xFFU);
    }
    if (i == 1) {
      return static_cast<std::uint8_t>(crc >> 8U);
    }
    return payload[i - 2];
  };
  const std::size_t stream_len = payload.size() + 2;
  for (std::size_t k = 0; k < n_frames; ++k) {
    hal::CanFrame& f = out[k];
    init_frame(f);
    const std::size_t begin = k * 7;
    const std::size_t n = std::min<std::size_t>(7, stream_len - begin);
    for (std::size_t i = 0; i < n; ++i) {
      f.data[i] = stream_byte(begin + i);
    }
    f.data[n] = encode_tail({k == 0, k + 1 == n_frames, (k % 2) == 1, header.transfer_id});
    f.len = static_cast<std::uint8_t>(n + 1);
  }
  return n_frames;
}

}  // namespace saflip::drivers::can::dronecan
