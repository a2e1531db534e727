#pragma once
// hal::LidarSource over a hal::DatagramSource: drains the datagrams that arrived, decodes each
// with the sensor's pure codec, assembles scans, and hands the newest finished scan to the
// caller (DESIGN 5). Velodyne and Ouster differ only in their codec and assembler.
//
// Bounded work per poll: at most max_batches_per_poll receive() batches, so a flood of packets
// can never hold the real-time thread; what is left stays in the source for the next poll. When
// two scans finish in one poll the older is superseded (counted), since the planner only ever
// wants the newest.
//
// init() allocates (the assembler's buffers); poll() does not. One thread.

#include <cstdint>

#include "saflip/hal/datagram.hpp"
#include "saflip/hal/lidar.hpp"
#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace saflip::drivers::lidar_source {

struct SourceLimits {
  std::uint32_t max_batches_per_poll = 16;
};

struct SourceCounters {
  std::uint64_t source_errors = 0;     // receive() returned -1
  std::uint64_t superseded_scans = 0;  // finished but replaced by a newer one in the same poll
};

class VelodyneSource final : public hal::LidarSource {
 public:
  /// False when the assembler refuses the configuration.
  bool init(const velodyne::ScanConfig& cfg, hal::DatagramSource& source, const SourceLimits& limits = {});
  hal::LidarPoll poll(hal::LidarScan& out) override;
  [[nodiscard]] const hal::LidarCounters& counters() const override { return assembler_.counters(); }
  [[nodiscard]] std::uint32_t rings() const override { return static_cast<std::uint32_t>(velodyne::kLasers); }
  [[nodiscard]] std::uint32_t max_columns() const override { return assembler_.max_columns(); }
  [[nodiscard]] const SourceCounters& source_counters() const { return counters_; }
  [[nodiscard]] const velodyne::ScanAssembler& assembler() const { return assembler_; }

 private:
  velodyne::ScanAssembler assembler_{};
  hal::DatagramSource* source_ = nullptr;
  SourceLimits limits_{};
  SourceCounters counters_{};
};

class OusterSource final : public hal::LidarSource {
 public:
  /// False (with `what` naming the problem) when the metadata does not fit the assembler.
  bool init(const ouster::SensorInfo& info, hal::DatagramSource& source, const char*& what,
            const SourceLimits& limits = {});
  hal::LidarPoll poll(hal::LidarScan& out) override;
  [[nodiscard]] const hal::LidarCounters& counters() const override { return assembler_.counters(); }
  [[nodiscard]] std::uint32_t rings() const override { return rings_; }
  [[nodiscard]] std::uint32_t max_columns() const override { return max_columns_; }
  [[nodiscard]] const SourceCounters& source_counters() const { return counters_; }

 private:
  ouster::ScanAssembler assembler_{};
  hal::DatagramSource* source_ = nullptr;
  SourceLimits limits_{};
  SourceCounters counters_{};
  std::uint32_t rings_ = 0;
  std::uint32_t max_columns_ = 0;
};

}  // namespace saflip::drivers::lidar_source
