// libFuzzer target: arbitrary bytes as a stream of CAN frames into the DroneCAN reassembler and
// decoders. Nothing may crash, hang or read out of bounds (ASan + UBSan), whatever arrives.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/reassembler.hpp"

namespace dc = saflip::drivers::can::dronecan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::Reassembler rx;
  (void)rx.add_type(dc::type_info<dc::NodeStatus>());
  (void)rx.add_type(dc::type_info<dc::RawImu>());
  (void)rx.add_type(dc::type_info<dc::AhrsSolution>());
  // Each frame: 4 bytes id (LE), 1 byte flags|len (bit 7 extended, bit 6 fd, bit 5 rtr, low 4 bits
  // length before clamping), 2 bytes time step in ms, then `len` data bytes.
  std::int64_t t_ns = 0;
  std::size_t i = 0;
  while (i + 7 <= size) {
    saflip::hal::CanFrame f;
    std::uint32_t id = 0;
    std::memcpy(&id, data + i, 4);
    const std::uint8_t flags = data[i + 4];
    t_ns += static_cast<std::int64_t>(data[i + 5] | (data[i + 6] << 8)) * 1'000'000;
    i += 7;
    f.id = id & 0x1FFFFFFFU;
    f.extended = (flags & 0x80U) != 0;
    f.fd = (flags & 0x40U) != 0;
    f.rtr = (flags & 0x20U) != 0;
    f.len = static_cast<std::uint8_t>(flags & 0x0FU);
    const std::size_t n = f.len <= size - i ? f.len : size - i;
    std::memcpy(f.data.data(), data + i, n < f.data.size() ? n : f.data.size());
    i += n;
    f.t_ns = t_ns;
    dc::RxTransfer t;
    if (rx.accept(f, t)) {
      dc::NodeStatus ns;
      dc::RawImu imu;
      dc::AhrsSolution sol;
      (void)dc::decode(t.payload, ns);
      (void)dc::decode(t.payload, imu);
      (void)dc::decode(t.payload, sol);
    }
    rx.expire(t_ns);
  }
  // The raw bytes as a payload of every type, too.
  const std::size_t n = size < 1023 ? size : 1023;
  dc::NodeStatus ns;
  dc::RawImu imu;
  dc::AhrsSolution sol;
  (void)dc::decode({data, n}, ns);
  (void)dc::decode({data, n}, imu);
  (void)dc::decode({data, n}, sol);
  return 0;
}
