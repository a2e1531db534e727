#pragma once
// The simulated VLP-16 (DESIGN 7): ray-casts the world from the moving sensor at each firing
// sequence's own time and writes byte-exact data packets with the firmware's own encoder, so the
// flight software decodes exactly what a real sensor would have sent.
//
// Motion: the sensor pose is interpolated along the vehicle's track (poses at the simulator's
// steps), per packet, so a scan taken while flying is smeared as a real one is.
//
// Speed: the packets of one advance() (the caller may pass the whole track since the last
// flight-software cycle: a dozen packets) are cast, given their range noise and encoded in
// parallel on a WorkerPool, one packet per task, and sent in order; each beam's direction in the
// sensor frame at azimuth 0 is computed once, so a packet costs one rotation per ray. Each packet
// draws its noise from its own generator (seeded by the LiDAR's seed and the packet's number), so
// the bytes do not depend on the number of threads.
//
// Host code: no allocation after construction; O(rays) per packet. Called from one thread (the
// pool's workers run only inside advance()).

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "saflip/core/pose.hpp"
#include "saflip/sim/common/random.hpp"
#include "saflip/sim/common/worker_pool.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/world/world.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"

namespace saflip::sim {

struct SimLidarConfig {
  drivers::velodyne::EncoderConfig encoder{};
  core::Transform T_base_sensor = core::Transform::Identity();
  double range_noise_m = 0.01;  // 1 sigma (VLP-16: +-3 cm typical accuracy)
  double max_range_m = 100.0;   // VLP-16 rated range; farther hits are no return
  std::uint64_t seed = 7;
  unsigned cast_threads = 0;             // WorkerPool threads, the caller's included (0: one per core)
  std::uint32_t max_batch_packets = 64;  // packets cast per batch at most (a longer track is split)
};

/// The vehicle's true pose at a simulator step.
struct TimedViewPose {
  std::int64_t t_ns = 0;
  core::ViewPose pose{};
};

class SimVelodyne {
 public:
  /// Allocates the packet buffers for max_batch_packets and starts the pool's threads.
  SimVelodyne(const World& world, const SimLidarConfig& cfg, MemoryDatagramLink& link, std::int64_t t0_ns);

  /// Emits, in time order, every packet whose time falls in (track.front().t_ns,
  /// track.back().t_ns], the vehicle moving linearly between consecutive track poses (times
  /// increasing). O(packets x 384 rays).
  void advance(std::span<const TimedViewPose> track);
  /// The same over one straight segment.
  void advance(std::int64_t t_from_ns, std::int64_t t_to_ns, const core::ViewPose& from, const core::ViewPose& to);

  [[nodiscard]] std::uint64_t packets() const { return packets_; }

 private:
  static constexpr std::size_t kColumns = 24;  // firing sequences per single-return packet
  static constexpr std::size_t kRays = kColumns * drivers::velodyne::kLasers;

  struct PendingPacket {
    std::int64_t t_ns = 0;
    double azimuth_cdeg = 0.0;
    double timestamp_us = 0.0;
    std::uint64_t number = 0;                                   // packets queued before this one: seeds its noise
    Eigen::Matrix3f R_map_beams = Eigen::Matrix3f::Identity();  // sensor pose x head azimuth
    Eigen::Vector3f origin_map_m = Eigen::Vector3f::Zero();
  };

  void queue_packet(std::int64_t t_ns, const core::Transform& T_map_sensor);
  void flush();
  /// Casts, adds noise to and encodes pending packets [begin, end): a WorkerPool task.
  static void make_packets(void* self, std::size_t begin, std::size_t end);

  const World& world_;
  WorkerPool pool_;
  SimLidarConfig cfg_;
  MemoryDatagramLink& link_;
  std::int64_t next_packet_ns_;
  double period_ns_;
  double azimuth_cdeg_ = 0.0;
  double azimuth_step_cdeg_;
  double timestamp_us_ = 0.0;
  // Each beam's direction in the sensor frame for a packet starting at azimuth 0 (the laser's
  // elevation and the azimuth the head has turned by its firing time), in casting order; and
  // where beam c * 16 + r sits in that order.
  std::array<Eigen::Vector3f, kRays> beam_cast_{};
  std::array<std::uint16_t, kRays> cast_slot_{};
  std::vector<PendingPacket> pending_;                                            // capacity max_batch_packets
  std::vector<std::array<std::uint8_t, drivers::velodyne::kPacketBytes>> bytes_;  // one per pending packet
  std::array<std::uint8_t, kRays> intensity_{};
  std::uint64_t queued_ = 0;
  std::uint64_t packets_ = 0;
};

}  // namespace saflip::sim
