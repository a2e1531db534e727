#include "saflip/sim/run/sim_lidar.hpp"

#include <cmath>
#include <numbers>

namespace saflip::sim {
namespace v = drivers::velodyne;

namespace {

core::ViewPose lerp(const core::ViewPose& a, const core::ViewPose& b, double s) {
  return {a.p_map_m + s * (b.p_map_m - a.p_map_m), a.yaw_rad + s * core::wrap_pi(b.yaw_rad - a.yaw_rad)};
}

}  // namespace

SimVelodyne::SimVelodyne(const World& world, const SimLidarConfig& cfg, MemoryDatagramLink& link, std::int64_t t0_ns)
    : world_(world),
      cfg_(cfg),
      link_(link),
      rng_(cfg.seed),
      next_packet_ns_(t0_ns),
      period_ns_(v::packet_period_us(cfg.encoder.mode) * 1000.0),
      azimuth_step_cdeg_(v::azimuth_step_per_packet_cdeg(cfg.encoder)) {
  const v::ModelInfo& info = v::model_info(cfg.encoder.model);
  const auto& laser_of_ring = v::laser_of_ring(cfg.encoder.model);
  for (std::size_t r = 0; r < v::kLasers; ++r) {
    const double w = info.vertical_deg[laser_of_ring[r]] * std::numbers::pi / 180.0;
    cos_w_[r] = static_cast<float>(std::cos(w));
    sin_w_[r] = static_cast<float>(std::sin(w));
  }
  intensity_.fill(60);
}

void SimVelodyne::advance(std::int64_t t_from_ns, std::int64_t t_to_ns, const core::ViewPose& from,
                          const core::ViewPose& to) {
  const double span_ns = static_cast<double>(t_to_ns - t_from_ns);
  while (next_packet_ns_ <= t_to_ns) {
    const double s = span_ns > 0.0 ? static_cast<double>(next_packet_ns_ - t_from_ns) / span_ns : 1.0;
    const core::ViewPose p = lerp(from, to, std::clamp(s, 0.0, 1.0));
    emit_packet(next_packet_ns_, p.to_pose().transform() * cfg_.T_base_sensor);
    next_packet_ns_ += static_cast<std::int64_t>(period_ns_);
  }
}

void SimVelodyne::emit_packet(std::int64_t t_ns, const core::Transform& T_map_sensor) {
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f origin = T_map_sensor.translation().cast<float>();
  // Each laser fires at its own time (block, sequence, laser offsets): its beam points where the
  // head has turned by then, which is the azimuth the decoder interpolates for that point.
  const double cdeg_per_ns = azimuth_step_cdeg_ / period_ns_;
  const auto& laser_of_ring = v::laser_of_ring(cfg_.encoder.model);
  for (std::size_t c = 0; c < kColumns; ++c) {
    const auto block = static_cast<std::uint32_t>(c / 2);
    const auto seq = static_cast<std::uint32_t>(c % 2);
    for (std::size_t r = 0; r < v::kLasers; ++r) {
      const double t_fire_ns = static_cast<double>(v::firing_offset_ns(block, seq, laser_of_ring[r]));
      const double az = (azimuth_cdeg_ + cdeg_per_ns * t_fire_ns) * std::numbers::pi / 18000.0;
      const auto ca = static_cast<float>(std::cos(az));
      const auto sa = static_cast<float>(std::sin(az));
      // REP-103 sensor frame, azimuth clockwise seen from above (DESIGN 5).
      const Eigen::Vector3f d_sensor(cos_w_[r] * ca, -cos_w_[r] * sa, sin_w_[r]);
      Ray& ray = rays_[c * v::kLasers + r];
      ray.origin_m = origin;
      ray.direction = R * d_sensor;
      ray.t_min = 0.3F;
      ray.t_max = static_cast<float>(cfg_.max_range_m);
    }
  }
  world_.cast_batch(rays_, hits_);
  for (std::size_t i = 0; i < kRays; ++i) {
    ranges_m_[i] = hits_[i].hit() ? hits_[i].distance + static_cast<float>(cfg_.range_noise_m * rng_.normal()) : 0.0F;
  }
  const auto ts_us = static_cast<std::uint32_t>(std::fmod(timestamp_us_, 3'600'000'000.0));
  v::encode_ranges(cfg_.encoder, ts_us, azimuth_cdeg_, ranges_m_, intensity_, {}, {}, packet_);
  link_.send(packet_, t_ns);
  ++packets_;
  azimuth_cdeg_ = std::fmod(azimuth_cdeg_ + azimuth_step_cdeg_, 36000.0);
  timestamp_us_ += period_ns_ / 1000.0;
}

}  // namespace saflip::sim
