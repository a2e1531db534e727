#pragma once
// hal::LidarSource implementations for real sensors: a UDP receiver (drivers/net) feeding the pure
// codecs and scan assembly. poll() drains what has arrived in recvmmsg batches and hands over the
// newest finished scan; when more than one scan finished since the last poll (the loop stalled)
// the older ones are counted in scans_overwritten(), never queued. Kernel receive times become
// each scan's t_ns.
//
// open() allocates and makes the system calls (start-up); poll() neither allocates nor blocks.

#include <cstdint>
#include <string>

#include "saflip/hal/lidar.hpp"
#include "saflip/net/udp_receiver.hpp"
#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/velodyne/velodyne_position.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace saflip::drivers::lidar {

class VelodyneUdpSource final : public hal::LidarSource {
 public:
  /// `data` for port 2368; `position` (nullptr: none) for the position packets on 8308.
  bool open(const net::UdpConfig& data, const net::UdpConfig* position, const velodyne::ScanConfig& scan,
            std::string& error);
  hal::LidarPoll poll(hal::LidarScan& out) override;
  [[nodiscard]] const hal::LidarCounters& counters() const override { return assembler_.counters(); }
  [[nodiscard]] std::uint32_t rings() const override { return static_cast<std::uint32_t>(velodyne::kLasers); }
  [[nodiscard]] std::uint32_t max_columns() const override { return assembler_.max_columns(); }

  [[nodiscard]] const net::UdpReceiver& data_socket() const { return data_; }
  [[nodiscard]] const net::UdpReceiver& position_socket() const { return position_; }
  /// Last good position packet (timestamp, PPS, NMEA) and how many arrived / were rejected.
  [[nodiscard]] const velodyne::PositionPacket& last_position() const { return last_position_; }
  [[nodiscard]] std::uint64_t position_packets() const { return position_packets_; }
  [[nodiscard]] std::uint64_t position_rejected() const { return position_rejected_; }
  [[nodiscard]] std::uint64_t scans_overwritten() const { return overwritten_; }
  [[nodiscard]] double rpm() const { return assembler_.rpm(); }

 private:
  net::UdpReceiver data_, position_;
  bool have_position_socket_ = false;
  velodyne::ScanAssembler assembler_;
  velodyne::PositionPacket last_position_{};
  std::uint64_t position_packets_ = 0, position_rejected_ = 0, overwritten_ = 0;
};

class OusterUdpSource final : public hal::LidarSource {
 public:
  /// `lidar` for port 7502; `imu` (nullptr: none) for the IMU packets on 7503.
  bool open(const net::UdpConfig& lidar, const net::UdpConfig* imu, const ouster::SensorInfo& info, std::string& error);
  hal::LidarPoll poll(hal::LidarScan& out) override;
  [[nodiscard]] const hal::LidarCounters& counters() const override { return assembler_.counters(); }
  [[nodiscard]] std::uint32_t rings() const override { return assembler_.info().pixels_per_column; }
  [[nodiscard]] std::uint32_t max_columns() const override { return assembler_.info().columns_per_frame; }

  [[nodiscard]] const net::UdpReceiver& lidar_socket() const { return lidar_; }
  [[nodiscard]] const net::UdpReceiver& imu_socket() const { return imu_; }
  [[nodiscard]] const ouster::ImuPacket& last_imu() const { return last_imu_; }
  [[nodiscard]] std::uint64_t imu_packets() const { return imu_packets_; }
  [[nodiscard]] std::uint64_t imu_rejected() const { return imu_rejected_; }
  [[nodiscard]] std::uint64_t scans_overwritten() const { return overwritten_; }

 private:
  net::UdpReceiver lidar_, imu_;
  bool have_imu_socket_ = false;
  ouster::ScanAssembler assembler_;
  ouster::ImuPacket last_imu_{};
  std::uint64_t imu_packets_ = 0, imu_rejected_ = 0, overwritten_ = 0;
};

}  // namespace saflip::drivers::lidar
