#include "saflip/sim/run/sim_lidar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace saflip::sim {
namespace v = drivers::velodyne;

namespace {

core::ViewPose lerp(const core::ViewPose& a, const core::ViewPose& b, double s) {
  return {a.p_map_m + s * (b.p_map_m - a.p_map_m), a.yaw_rad + s * core::wrap_pi(b.yaw_rad - a.yaw_rad)};
}

constexpr double kRadPerCdeg = std::numbers::pi / 18000.0;

}  // namespace

SimVelodyne::SimVelodyne(const World& world, const SimLidarConfig& cfg, MemoryDatagramLink& link, std::int64_t t0_ns)
    : world_(world),
      pool_(cfg.cast_threads),
      cfg_(cfg),
      link_(link),
      next_packet_ns_(t0_ns),
      period_ns_(v::packet_period_us(cfg.encoder.mode) * 1000.0),
      azimuth_step_cdeg_(v::azimuth_step_per_packet_cdeg(cfg.encoder)) {
  cfg_.max_batch_packets = std::max<std::uint32_t>(1, cfg.max_batch_packets);
  const v::ModelInfo& info = v::model_info(cfg.encoder.model);
  const auto& laser_of_ring = v::laser_of_ring(cfg.encoder.model);
  // Each laser fires at its own time (block, sequence, laser offsets): its beam points where the
  // head has turned by then, which is the azimuth the decoder interpolates for that point. Beams
  // are cast laser by laser (beam c * 16 + r in slot r * 24 + c): Embree traces 16 consecutive rays
  // together, and 16 firings of one laser 0.2 deg apart stay far more coherent than one firing's
  // 16 lasers fanned over 30 deg.
  const double cdeg_per_ns = azimuth_step_cdeg_ / period_ns_;
  for (std::size_t c = 0; c < kColumns; ++c) {
    const auto block = static_cast<std::uint32_t>(c / 2);
    const auto seq = static_cast<std::uint32_t>(c % 2);
    for (std::size_t r = 0; r < v::kLasers; ++r) {
      const double w = info.vertical_deg[laser_of_ring[r]] * std::numbers::pi / 180.0;
      const double az =
          cdeg_per_ns * static_cast<double>(v::firing_offset_ns(block, seq, laser_of_ring[r])) * kRadPerCdeg;
      const std::size_t slot = r * kColumns + c;
      // REP-103 sensor frame, azimuth clockwise seen from above (DESIGN 5).
      beam_cast_[slot] =
          Eigen::Vector3d(std::cos(w) * std::cos(az), -std::cos(w) * std::sin(az), std::sin(w)).cast<float>();
      cast_slot_[c * v::kLasers + r] = static_cast<std::uint16_t>(slot);
    }
  }
  intensity_.fill(60);
  pending_.reserve(cfg_.max_batch_packets);
  bytes_.resize(cfg_.max_batch_packets);
}

void SimVelodyne::advance(std::int64_t t_from_ns, std::int64_t t_to_ns, const core::ViewPose& from,
                          const core::ViewPose& to) {
  const std::array<TimedViewPose, 2> track{TimedViewPose{t_from_ns, from}, TimedViewPose{t_to_ns, to}};
  advance(track);
}

void SimVelodyne::advance(std::span<const TimedViewPose> track) {
  if (track.empty()) {
    return;
  }
  std::size_t seg = 0;  // next_packet_ns_ lies in (track[seg].t, track[seg + 1].t]
  while (next_packet_ns_ <= track.back().t_ns) {
    while (seg + 2 < track.size() && next_packet_ns_ > track[seg + 1].t_ns) {
      ++seg;
    }
    const TimedViewPose& a = track[seg];
    const TimedViewPose& b = track[std::min(seg + 1, track.size() - 1)];
    const double span_ns = static_cast<double>(b.t_ns - a.t_ns);
    const double s = span_ns > 0.0 ? static_cast<double>(next_packet_ns_ - a.t_ns) / span_ns : 1.0;
    const core::ViewPose p = lerp(a.pose, b.pose, std::clamp(s, 0.0, 1.0));
    queue_packet(next_packet_ns_, p.to_pose().transform() * cfg_.T_base_sensor);
    next_packet_ns_ += static_cast<std::int64_t>(period_ns_);
    if (pending_.size() == cfg_.max_batch_packets) {
      flush();
    }
  }
  flush();
}

void SimVelodyne::queue_packet(std::int64_t t_ns, const core::Transform& T_map_sensor) {
  // The head's azimuth at the packet's first firing turns every beam about the sensor's z axis
  // (clockwise, hence -azimuth), then the sensor's pose takes it to map. The rays themselves are
  // made in the packet's task, in parallel.
  const double az0 = azimuth_cdeg_ * kRadPerCdeg;
  PendingPacket p;
  p.t_ns = t_ns;
  p.azimuth_cdeg = azimuth_cdeg_;
  p.timestamp_us = timestamp_us_;
  p.number = queued_++;
  p.R_map_beams = (T_map_sensor.linear() * Eigen::AngleAxisd(-az0, Eigen::Vector3d::UnitZ()).matrix()).cast<float>();
  p.origin_map_m = T_map_sensor.translation().cast<float>();
  pending_.push_back(p);
  azimuth_cdeg_ = std::fmod(azimuth_cdeg_ + azimuth_step_cdeg_, 36000.0);
  timestamp_us_ += period_ns_ / 1000.0;
}

void SimVelodyne::make_packets(void* self, std::size_t begin, std::size_t end) {
  auto& me = *static_cast<SimVelodyne*>(self);
  std::array<Ray, kRays> rays;  // on this thread's stack: 12 KB
  std::array<RayHit, kRays> hits;
  std::array<float, kRays> ranges_m{};
  for (std::size_t k = begin; k < end; ++k) {
    const PendingPacket& p = me.pending_[k];
    for (std::size_t j = 0; j < kRays; ++j) {
      rays[j].origin_m = p.origin_map_m;
      rays[j].direction = p.R_map_beams * me.beam_cast_[j];
      rays[j].t_min = 0.3F;
      rays[j].t_max = static_cast<float>(me.cfg_.max_range_m);
    }
    me.world_.cast_batch(rays, hits);
    Rng noise(me.cfg_.seed ^ (0x9E3779B97F4A7C15ULL * (p.number + 1)));
    for (std::size_t i = 0; i < kRays; ++i) {
      const RayHit& h = hits[me.cast_slot_[i]];
      ranges_m[i] = h.hit() ? h.distance + static_cast<float>(me.cfg_.range_noise_m * noise.normal()) : 0.0F;
    }
    const auto ts_us = static_cast<std::uint32_t>(std::fmod(p.timestamp_us, 3'600'000'000.0));
    v::encode_ranges(me.cfg_.encoder, ts_us, p.azimuth_cdeg, ranges_m, me.intensity_, {}, {}, me.bytes_[k]);
  }
}

void SimVelodyne::flush() {
  if (pending_.empty()) {
    return;
  }
  pool_.run(pending_.size(), 1, &SimVelodyne::make_packets, this);
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    link_.send(bytes_[k], pending_[k].t_ns);
    ++packets_;
  }
  pending_.clear();
}

}  // namespace saflip::sim
