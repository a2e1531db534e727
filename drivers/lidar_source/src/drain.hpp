#pragma once
// The poll loop both LiDAR sources share: at most max_batches_per_poll receive() batches, each
// datagram handed to `add` (which decodes and assembles, and returns true when it finished a
// scan and copied it into the caller's scan); the newest finished scan wins. No allocation.

#include "saflip/lidar_source/packet_lidar_source.hpp"

namespace saflip::drivers::lidar_source::detail {

template <typename AddFn>
hal::LidarPoll drain(hal::DatagramSource* source, const SourceLimits& limits, SourceCounters& counters, AddFn&& add) {
  if (source == nullptr) {
    return hal::LidarPoll::kError;
  }
  bool delivered = false;
  for (std::uint32_t b = 0; b < limits.max_batches_per_poll; ++b) {
    const int n = source->receive();
    if (n < 0) {
      ++counters.source_errors;
      return delivered ? hal::LidarPoll::kScan : hal::LidarPoll::kError;
    }
    if (n == 0) {
      break;
    }
    for (int i = 0; i < n; ++i) {
      if (add(source->datagram(static_cast<std::size_t>(i)))) {
        counters.superseded_scans += delivered ? 1U : 0U;
        delivered = true;
      }
    }
  }
  return delivered ? hal::LidarPoll::kScan : hal::LidarPoll::kNothing;
}

}  // namespace saflip::drivers::lidar_source::detail
