#include "saflip/lidar/udp_lidar_source.hpp"

namespace saflip::drivers::lidar {
namespace {

// Drains one socket: batches until a call returns nothing (bounded so a flood cannot hold the
// real-time thread: 64 batches = 2048 datagrams, over a second of Ouster data).
template <typename Fn>
bool drain(net::UdpReceiver& rx, Fn&& on_datagram) {
  for (int batch = 0; batch < 64; ++batch) {
    const int n = rx.receive();
    if (n < 0) {
      return false;
    }
    for (int i = 0; i < n; ++i) {
      on_datagram(rx.datagram(static_cast<std::size_t>(i)));
    }
    if (n == 0) {
      break;
    }
  }
  return true;
}

}  // namespace

bool VelodyneUdpSource::open(const net::UdpConfig& data, const net::UdpConfig* position,
                             const velodyne::ScanConfig& scan, std::string& error) {
  if (!assembler_.init(scan)) {
    error = "velodyne: min_rpm must be within 60 .. 1200";
    return false;
  }
  // data.max_datagram_bytes (default 64 KiB) stays large so that wrong-size packets reach the
  // decoder and are counted there by reason.
  if (!data_.open(data, error)) {
    return false;
  }
  have_position_socket_ = position != nullptr;
  if (have_position_socket_) {
    net::UdpConfig p = *position;
    p.max_datagram_bytes = 2048;
    p.batch = 4;
    if (!position_.open(p, error)) {
      return false;
    }
  }
  return true;
}

hal::LidarPoll VelodyneUdpSource::poll(hal::LidarScan& out) {
  int finished = 0;
  const velodyne::Model model = assembler_.config().model;
  const bool ok = drain(data_, [&](const net::Received& d) {
    velodyne::Packet pkt;
    hal::LidarDrop why{};
    if (!velodyne::decode_packet(d.payload, model, pkt, why)) {
      assembler_.counters().count(why);
      return;
    }
    finished += assembler_.add(pkt, d.t_ns) ? 1 : 0;
  });
  if (have_position_socket_) {
    drain(position_, [&](const net::Received& d) {
      velodyne::PositionPacket pos;
      hal::LidarDrop why{};
      if (velodyne::decode_position_packet(d.payload, pos, why)) {
        last_position_ = pos;
        ++position_packets_;
      } else {
        ++position_rejected_;
      }
    });
  }
  if (finished > 1) {
    overwritten_ += static_cast<std::uint64_t>(finished - 1);
  }
  if (finished > 0 && out.copy_from(assembler_.completed())) {
    return hal::LidarPoll::kScan;
  }
  return ok ? hal::LidarPoll::kNothing : hal::LidarPoll::kError;
}

bool OusterUdpSource::open(const net::UdpConfig& lidar, const net::UdpConfig* imu, const ouster::SensorInfo& info,
                           std::string& error) {
  const char* what = nullptr;
  if (!assembler_.init(info, what)) {
    error = std::string("ouster metadata: ") + what;
    return false;
  }
  if (!lidar_.open(lidar, error)) {
    return false;
  }
  have_imu_socket_ = imu != nullptr;
  if (have_imu_socket_) {
    net::UdpConfig i = *imu;
    i.max_datagram_bytes = 2048;
    i.batch = 8;
    if (!imu_.open(i, error)) {
      return false;
    }
  }
  return true;
}

hal::LidarPoll OusterUdpSource::poll(hal::LidarScan& out) {
  int finished = 0;
  const bool ok = drain(lidar_, [&](const net::Received& d) { finished += assembler_.add(d.payload, d.t_ns) ? 1 : 0; });
  if (have_imu_socket_) {
    drain(imu_, [&](const net::Received& d) {
      ouster::ImuPacket imu;
      hal::LidarDrop why{};
      if (ouster::decode_imu_packet(d.payload, imu, why)) {
        last_imu_ = imu;
        ++imu_packets_;
      } else {
        ++imu_rejected_;
      }
    });
  }
  if (finished > 1) {
    overwritten_ += static_cast<std::uint64_t>(finished - 1);
  }
  if (finished > 0 && out.copy_from(assembler_.completed())) {
    return hal::LidarPoll::kScan;
  }
  return ok ? hal::LidarPoll::kNothing : hal::LidarPoll::kError;
}

}  // namespace saflip::drivers::lidar
