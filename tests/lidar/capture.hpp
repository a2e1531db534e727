#pragma once
// Test helpers: load a capture from ../shared/data/lidar and hand its UDP payloads (or raw
// records) to a callback. Allocates (test-only).

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "saflip/pcap/pcap_file.hpp"
#include "saflip/pcap/pcap_reader.hpp"

namespace saflip::test {

inline std::string lidar_data(const std::string& rel) {
  return std::string(SAFLIP_SHARED_DATA) + "/lidar/" + rel;
}

inline std::vector<std::uint8_t> load(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  std::string err;
  EXPECT_TRUE(drivers::pcap::load_file(path, bytes, err)) << err;
  return bytes;
}

/// Every datagram of a pcap; returns the reader's final counters. Fails the test on a read error.
inline drivers::pcap::PcapCounters for_each_datagram(const std::vector<std::uint8_t>& file,
                                                     const std::function<void(const drivers::pcap::Datagram&)>& fn) {
  drivers::pcap::PcapReader reader;
  EXPECT_TRUE(reader.open(file)) << drivers::pcap::to_string(reader.error());
  drivers::pcap::Datagram d;
  drivers::pcap::ReadResult r;
  while ((r = reader.next(d)) == drivers::pcap::ReadResult::kDatagram) {
    fn(d);
  }
  EXPECT_EQ(r, drivers::pcap::ReadResult::kEnd) << drivers::pcap::to_string(reader.error());
  return reader.counters();
}

}  // namespace saflip::test
