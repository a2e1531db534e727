#pragma once
// The simulated VLP-16 (DESIGN 7): ray-casts the world from the moving sensor at each firing
// sequence's own time and writes byte-exact data packets with the firmware's own encoder, so the
// flight software decodes exactly what a real sensor would have sent.
//
// Motion: the sensor pose is interpolated between the vehicle poses at the start and end of each
// simulator step, per packet, so a scan taken while flying is smeared as a real one is.
//
// Host code: no allocation after construction; O(rays) per packet. One thread.

#include <array>
#include <cstdint>

#include "saflip/core/pose.hpp"
#include "saflip/sim/common/random.hpp"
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
};

class SimVelodyne {
 public:
  SimVelodyne(const World& world, const SimLidarConfig& cfg, MemoryDatagramLink& link, std::int64_t t0_ns);

  /// Emits every packet whose time falls in (t_from_ns, t_to_ns], the vehicle moving linearly
  /// from `from` to `to` over that interval. O(packets x 384 rays).
  void advance(std::int64_t t_from_ns, std::int64_t t_to_ns, const core::ViewPose& from, const core::ViewPose& to);

  [[nodiscard]] std::uint64_t packets() const { return packets_; }

 private:
  static constexpr std::size_t kColumns = 24;  // firing sequences per single-return packet
  static constexpr std::size_t kRays = kColumns * drivers::velodyne::kLasers;

  void emit_packet(std::int64_t t_ns, const core::Transform& T_map_sensor);

  const World& world_;
  SimLidarConfig cfg_;
  MemoryDatagramLink& link_;
  Rng rng_;
  std::int64_t next_packet_ns_;
  double period_ns_;
  double azimuth_cdeg_ = 0.0;
  double azimuth_step_cdeg_;
  double timestamp_us_ = 0.0;
  std::array<float, drivers::velodyne::kLasers> cos_w_{}, sin_w_{};  // by ring
  std::array<Ray, kRays> rays_{};
  std::array<RayHit, kRays> hits_{};
  std::array<float, kRays> ranges_m_{};
  std::array<std::uint8_t, kRays> intensity_{};
  std::array<std::uint8_t, drivers::velodyne::kPacketBytes> packet_{};
  std::uint64_t packets_ = 0;
};

}  // namespace saflip::sim
