#include "drain.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"

namespace saflip::drivers::lidar_source {

bool VelodyneSource::init(const velodyne::ScanConfig& cfg, hal::DatagramSource& source, const SourceLimits& limits) {
  source_ = &source;
  limits_ = limits;
  counters_ = {};
  return limits.max_batches_per_poll > 0 && assembler_.init(cfg);
}

hal::LidarPoll VelodyneSource::poll(hal::LidarScan& out) {
  return detail::drain(source_, limits_, counters_, [&](const hal::Datagram& d) {
    velodyne::Packet pkt;
    hal::LidarDrop why = hal::LidarDrop::kWrongSize;
    if (!velodyne::decode_packet(d.payload, assembler_.config().model, pkt, why)) {
      assembler_.counters().count(why);  // add() counts the packets it receives
      return false;
    }
    return assembler_.add(pkt, d.t_ns) && out.copy_from(assembler_.completed());
  });
}

}  // namespace saflip::drivers::lidar_source
