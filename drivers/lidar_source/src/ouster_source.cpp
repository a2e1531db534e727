#include "saflip/lidar_source/packet_lidar_source.hpp"

namespace saflip::drivers::lidar_source {

bool OusterSource::init(const ouster::SensorInfo& info, hal::DatagramSource& source, const char*& what,
                        const SourceLimits& limits) {
  source_ = &source;
  limits_ = limits;
  counters_ = {};
  if (limits.max_batches_per_poll == 0) {
    what = "max_batches_per_poll must be at least 1";
    return false;
  }
  if (!assembler_.init(info, what)) {
    return false;
  }
  rings_ = info.pixels_per_column;
  max_columns_ = info.columns_per_frame;
  return true;
}

hal::LidarPoll OusterSource::poll(hal::LidarScan& out) {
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
      // The assembler checks and counts the packet itself (it owns the drop reasons).
      if (assembler_.add(d.payload, d.t_ns) && out.copy_from(assembler_.completed())) {
        counters_.superseded_scans += delivered ? 1U : 0U;
        delivered = true;
      }
    }
  }
  return delivered ? hal::LidarPoll::kScan : hal::LidarPoll::kNothing;
}

}  // namespace saflip::drivers::lidar_source
