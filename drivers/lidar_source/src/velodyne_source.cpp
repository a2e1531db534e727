#include "saflip/lidar_source/packet_lidar_source.hpp"

namespace saflip::drivers::lidar_source {

bool VelodyneSource::init(const velodyne::ScanConfig& cfg, hal::DatagramSource& source, const SourceLimits& limits) {
  source_ = &source;
  limits_ = limits;
  counters_ = {};
  return limits.max_batches_per_poll > 0 && assembler_.init(cfg);
}

hal::LidarPoll VelodyneSource::poll(hal::LidarScan& out) {
  if (source_ == nullptr) {
    return hal::LidarPoll::kError;
  }
  bool delivered = false;
  for (std::uint32_t b = 0; b < limits_.max_batches_per_poll; ++b) {
    const int n = source_->receive();
    if (n < 0) {
      ++counters_.source_errors;
      return delivered ? hal::LidarPoll::kScan : hal::LidarPoll::kError;
    }
    if (n == 0) {
      break;
    }
    for (int i = 0; i < n; ++i) {
      const hal::Datagram d = source_->datagram(static_cast<std::size_t>(i));
      velodyne::Packet pkt;
      hal::LidarDrop why = hal::LidarDrop::kWrongSize;
      if (!velodyne::decode_packet(d.payload, assembler_.config().model, pkt, why)) {
        assembler_.counters().count(why);  // add() counts the packets it receives
        continue;
      }
      if (assembler_.add(pkt, d.t_ns) && out.copy_from(assembler_.completed())) {
        counters_.superseded_scans += delivered ? 1U : 0U;
        delivered = true;
      }
    }
  }
  return delivered ? hal::LidarPoll::kScan : hal::LidarPoll::kNothing;
}

}  // namespace saflip::drivers::lidar_source
