// libFuzzer target: Velodyne data and position packets through decode and scan assembly.
// Input: one option byte (model, dual pick), then length-prefixed packets (fuzz_input.hpp).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"
#include "saflip/velodyne/velodyne_position.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace v = saflip::drivers::velodyne;

namespace {

void check_scan(const saflip::hal::LidarScan& s) {
  // Invariants every consumer relies on: NaN exactly where invalid, finite ranges elsewhere.
  for (std::size_t i = 0; i < s.size(); ++i) {
    const bool valid = s.valid()[i] != 0;
    if (valid != std::isfinite(s.xyz_m()[i].x()) || (valid && !(s.range_m()[i] > 0.0F))) {
      std::abort();
    }
  }
  if (s.columns() > s.max_columns()) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  static v::ScanAssembler assemblers[6];
  static bool ready = false;
  if (!ready) {
    for (int m = 0; m < 3; ++m) {
      for (int d = 0; d < 2; ++d) {
        v::ScanConfig cfg{static_cast<v::Model>(m)};
        cfg.dual_pick = d == 0 ? v::DualPick::kLast : v::DualPick::kStrongest;
        assemblers[2 * m + d].init(cfg);
      }
    }
    ready = true;
  }
  const int model = data[0] % 3;
  // A fresh assembler per input keeps runs independent and reproducible.
  v::ScanAssembler& a = assemblers[2 * model + (data[0] >> 7)];
  a.reset();
  saflip::fuzz::PacketSplitter split({data + 1, size - 1});
  std::span<const std::uint8_t> p;
  while (split.next(p)) {
    saflip::hal::LidarDrop why{};
    v::PositionPacket pos;
    if (v::decode_position_packet(p, pos, why) && pos.nmea_length > v::kNmeaMaxBytes) {
      std::abort();
    }
    v::Packet pkt;
    if (!v::decode_packet(p, static_cast<v::Model>(model), pkt, why)) {
      continue;
    }
    std::array<std::uint8_t, v::kPacketBytes> again{};
    v::encode_packet(pkt, again);  // decode -> encode is the identity on accepted packets
    v::Packet twice;
    if (!v::decode_packet(again, static_cast<v::Model>(model), twice, why) || twice.timestamp_us != pkt.timestamp_us) {
      std::abort();
    }
    if (a.add(pkt, 0)) {
      check_scan(a.completed());
    }
  }
  if (a.flush()) {
    check_scan(a.completed());
  }
  return 0;
}
