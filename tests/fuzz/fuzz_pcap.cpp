// libFuzzer target: the pcap reader (global header, records, Ethernet/VLAN/IPv4/UDP, fragment
// reassembly) and the raw reader, over arbitrary bytes.
#include <cstdint>
#include <cstdlib>

#include "saflip/pcap/pcap_reader.hpp"

namespace pc = saflip::drivers::pcap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> file(data, size);
  static pc::PcapReader reader;  // reassembly slots allocated once
  if (reader.open(file)) {
    pc::Datagram d;
    std::size_t total = 0;
    while (reader.next(d) == pc::ReadResult::kDatagram) {
      if (d.payload.size() > 65535) {
        std::abort();
      }
      for (std::uint8_t b : d.payload) {
        total += b;  // touch every byte: ASan checks the view
      }
    }
    if (reader.error() != pc::PcapError::kNone && reader.error_offset() > size) {
      std::abort();
    }
    (void)total;
  }
  pc::RawReader raw;
  raw.open(file, size > 0 ? (data[0] % 64) + 1 : 1);
  std::span<const std::uint8_t> p;
  while (raw.next(p) == pc::ReadResult::kDatagram) {
  }
  return 0;
}
