#pragma once
// hal::ImuSource backed by uavcan.equipment.ahrs.RawIMU from one configured DroneCAN node.
// Converts FRD -> FLU once, here (DESIGN 3); tracks the node's NodeStatus health, counts lost
// transfers from transfer-ID gaps, and reports staleness. Optionally publishes saflip's own
// NodeStatus on the same bus.
//
// Memory: fixed buffers inside the object; poll() and status() never allocate.
// Thread context: the real-time thread that owns the bus.

#include <array>
#include <cstdint>
#include <optional>

#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/node_status_publisher.hpp"
#include "saflip/dronecan/reassembler.hpp"
#include "saflip/hal/can.hpp"
#include "saflip/hal/imu.hpp"

namespace saflip::drivers::can::dronecan {

struct ImuSourceConfig {
  std::uint8_t imu_node_id = 0;                        // the node whose RawIMU is used (1..127)
  std::int64_t stale_after_ns = 100'000'000;           // no RawIMU for this long -> kStale
  std::uint8_t own_node_id = 0;                        // saflip's node id for NodeStatus; 0: don't publish
  std::int64_t node_offline_after_ns = 3'000'000'000;  // DroneCAN: offline after 3 s of silence
};

/// Counters beyond hal::ImuStatus, for logs and tests.
struct ImuSourceCounters {
  std::uint64_t raw_imu_transfers = 0;
  std::uint64_t lost_transfers = 0;   // from transfer-ID gaps
  std::uint64_t decode_failures = 0;  // complete transfers whose payload did not decode
  std::uint64_t other_nodes = 0;      // RawIMU transfers from nodes other than imu_node_id
  std::uint64_t ring_overflows = 0;   // samples dropped because poll() was called too rarely
  std::uint64_t node_status_received = 0;
};

class DroneCanImuSource final : public hal::ImuSource {
 public:
  /// Validates the config (node ids 1..127, positive limits); false and nothing else on error.
  /// `start_ns` is the time saflip's uptime counts from.
  [[nodiscard]] static bool valid(const ImuSourceConfig& cfg);
  DroneCanImuSource(hal::CanBus& bus, const ImuSourceConfig& cfg, std::int64_t start_ns);

  std::size_t poll(std::int64_t now_ns, std::span<hal::ImuSample> out) override;
  [[nodiscard]] hal::ImuStatus status(std::int64_t now_ns) const override;

  [[nodiscard]] const ImuSourceCounters& counters() const { return counters_; }
  [[nodiscard]] const Reassembler& reassembler() const { return reassembler_; }
  /// Last NodeStatus of the IMU node, if any.
  [[nodiscard]] const std::optional<NodeStatus>& imu_node_status() const { return node_status_; }

 private:
  static constexpr std::size_t kRing = 32;
  static constexpr std::size_t kBatch = 32;

  void on_transfer(const RxTransfer& t);
  void push(const hal::ImuSample& s);

  hal::CanBus& bus_;
  ImuSourceConfig cfg_;
  Reassembler reassembler_;
  NodeStatusPublisher publisher_;
  std::array<hal::CanFrame, kBatch> frames_{};
  std::array<hal::ImuSample, kRing> ring_{};
  std::size_t ring_head_ = 0;
  std::size_t ring_size_ = 0;
  std::optional<NodeStatus> node_status_;
  std::int64_t node_status_t_ns_ = 0;
  std::optional<std::uint8_t> last_tid_;
  std::int64_t last_sample_t_ns_ = 0;
  std::uint64_t samples_ = 0;
  ImuSourceCounters counters_;
};

}  // namespace saflip::drivers::can::dronecan
