#include "drain.hpp"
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
  // The assembler checks and counts each packet itself (it owns the drop reasons).
  return detail::drain(source_, limits_, counters_, [&](const hal::Datagram& d) {
    return assembler_.add(d.payload, d.t_ns) && out.copy_from(assembler_.completed());
  });
}

}  // namespace saflip::drivers::lidar_source
