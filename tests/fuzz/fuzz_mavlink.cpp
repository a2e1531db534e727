// libFuzzer target: arbitrary bytes through the MAVLink 2 parser, as UDP datagrams or as a serial
// byte stream, with and without a signing key. Nothing may crash, hang or read out of bounds
// (ASan + UBSan); every accepted frame decodes, and re-encoding its message gives back its
// payload (the codec's truncation is canonical).
// Input: one option byte (bit 0: parser has the key; bit 1: serial stream, chunk size from the
// second byte), then length-prefixed datagrams (fuzz_input.hpp) or the stream.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "fuzz_input.hpp"
#include "fuzz_mavlink_key.hpp"
#include "saflip/mavlink/fields.hpp"
#include "saflip/mavlink/frame.hpp"

namespace mv = saflip::drivers::mavlink;

namespace {

void check_frame(const mv::Frame& f) {
  if (f.info == nullptr || f.info->id != f.msgid) {
    std::abort();
  }
  std::size_t n = 0;
  mv::FrameBuffer again{};
  mv::FrameWriter w(f.sysid, f.compid);
  if (!mv::visit_frame(f, [&](const auto& m) { n = w.write(m, again); })) {
    std::abort();  // the parser handed out a message the codec does not know
  }
  // The payload as the codec would send it: the known layout, trailing zeros cut, but never the
  // first byte (MAVLink 2 truncation). A received frame may be shorter than that, even empty: the
  // parser zero-fills, so the codec sends its one zero byte back.
  std::size_t want = std::max<std::size_t>(1, std::min<std::size_t>(f.len, f.info->max_bytes));
  while (want > 1 && f.payload[want - 1] == 0) {
    --want;
  }
  if (n != mv::kHeaderBytes + want + mv::kChecksumBytes ||
      std::memcmp(again.data() + mv::kHeaderBytes, f.payload.data(), want) != 0) {
    std::abort();
  }
}

void drain(mv::Parser& p, std::span<const std::uint8_t> bytes) {
  mv::Frame f;
  for (;;) {
    const mv::ParseEvent ev = p.parse(bytes, f);
    if (ev == mv::ParseEvent::kNeedMore) {
      break;
    }
    if (ev == mv::ParseEvent::kFrame) {
      check_frame(f);
    }
  }
  if (!bytes.empty()) {
    std::abort();  // kNeedMore means the input was used up
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) {
    return 0;
  }
  mv::Parser p;  // fresh per input: runs are independent and reproducible
  if ((data[0] & 1U) != 0) {
    p.set_signing_key(saflip::fuzz::kMavlinkFuzzKey);
  }
  if ((data[0] & 2U) != 0) {
    const std::size_t chunk = 1U + data[1] % 64U;
    for (std::size_t i = 2; i < size; i += chunk) {
      drain(p, {data + i, std::min(chunk, size - i)});
    }
    return 0;
  }
  saflip::fuzz::PacketSplitter split({data + 1, size - 1});
  std::span<const std::uint8_t> datagram;
  while (split.next(datagram)) {
    drain(p, datagram);
    p.end_of_datagram();
  }
  const mv::ParserCounters& c = p.counters();
  if (c.frames + c.dropped_total() > c.bytes) {
    std::abort();  // every frame or drop consumed at least one byte
  }
  return 0;
}
