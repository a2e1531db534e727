#include "saflip/velodyne/velodyne_scan.hpp"

#include <cmath>
#include <numbers>

namespace saflip::drivers::velodyne {
namespace {

constexpr std::int32_t kHalfTurn = kAzimuthUnitsPerRev / 2;

std::uint32_t packet_period_ns(ReturnMode m) {
  return m == ReturnMode::kDual ? kBlocks / 2 * kBlockDurationNs : kBlocks * kBlockDurationNs;
}

}  // namespace

bool ScanAssembler::init(const ScanConfig& cfg) {
  if (!(cfg.min_rpm >= 60.0 && cfg.min_rpm <= 1200.0)) {
    return false;
  }
  cfg_ = cfg;
  // Columns per second are fixed by the firing rate (2 per 110.592 us block); a slower rotation
  // only makes the revolution longer. 5 % margin for clock and rate jitter.
  const double columns_per_s = 2.0 * 1e9 / static_cast<double>(kBlockDurationNs);
  max_columns_ = static_cast<std::uint32_t>(std::ceil(columns_per_s * 60.0 / cfg.min_rpm * 1.05)) + 24;
  for (auto& s : scans_) {
    s.init(static_cast<std::uint32_t>(kLasers), max_columns_);
    s.reset(static_cast<std::uint32_t>(kLasers));
  }
  cos_az_.resize(kAzimuthUnitsPerRev);
  sin_az_.resize(kAzimuthUnitsPerRev);
  for (std::uint32_t a = 0; a < kAzimuthUnitsPerRev; ++a) {
    const double rad = static_cast<double>(a) * std::numbers::pi / 18000.0;
    cos_az_[a] = static_cast<float>(std::cos(rad));
    sin_az_[a] = static_cast<float>(std::sin(rad));
  }
  const ModelInfo& info = model_info(cfg.model);
  for (std::size_t l = 0; l < kLasers; ++l) {
    const double w = static_cast<double>(info.vertical_deg[l]) * std::numbers::pi / 180.0;
    cos_vert_[l] = static_cast<float>(std::cos(w));
    sin_vert_[l] = static_cast<float>(std::sin(w));
  }
  ring_of_laser_ = ring_of_laser(cfg.model);
  reset();
  return true;
}

void ScanAssembler::reset() {
  counters_ = {};
  in_scan_ = have_prev_ = false;
  sequence_ = 0;
  rpm_ = 0.0;
}

std::uint32_t ScanAssembler::offset_in_scan_ns(std::uint32_t packet_us, std::uint32_t in_packet_ns) const {
  const std::uint64_t dt_us =
      (static_cast<std::uint64_t>(packet_us) + kMicrosPerHour - scan_start_us_) % kMicrosPerHour;
  const std::uint64_t t = dt_us * 1000U + in_packet_ns;
  if (t < scan_start_offset_ns_) {
    return 0;
  }
  const std::uint64_t off = t - scan_start_offset_ns_;
  return off > 0xFFFFFFFFU ? 0xFFFFFFFFU : static_cast<std::uint32_t>(off);
}

void ScanAssembler::begin_scan(bool at_wrap, std::int64_t t_recv_ns, std::uint32_t packet_us,
                               std::uint32_t first_offset_ns) {
  hal::LidarScan& s = scans_[cur_];
  s.reset(static_cast<std::uint32_t>(kLasers));
  s.meta.t_ns = t_recv_ns;
  s.meta.sensor_time_ns = static_cast<std::int64_t>(packet_us) * 1000 + first_offset_ns;
  in_scan_ = true;
  started_at_wrap_ = at_wrap;
  scan_start_us_ = packet_us;
  scan_start_offset_ns_ = first_offset_ns;
  scan_packets_ = 0;
  scan_lost_packets_ = 0;
  scan_lost_columns_ = 0;
}

void ScanAssembler::finish_scan(bool ended_at_wrap) {
  hal::LidarScan& s = scans_[cur_];
  s.meta.sequence = sequence_;
  s.meta.frame_id = static_cast<std::uint32_t>(sequence_);
  ++sequence_;
  s.meta.packets_used = scan_packets_;
  s.meta.lost_packets = scan_lost_packets_;
  s.meta.lost_columns = scan_lost_columns_;
  s.meta.complete = started_at_wrap_ && ended_at_wrap && scan_lost_packets_ == 0;
  if (s.meta.complete) {
    ++counters_.scans_complete;
  } else {
    ++counters_.scans_partial;
  }
  done_ = cur_;
  cur_ = 1 - cur_;
  in_scan_ = false;
}

bool ScanAssembler::flush() {
  if (!in_scan_ || scans_[cur_].columns() == 0) {
    in_scan_ = false;
    return false;
  }
  finish_scan(false);
  return true;
}

bool ScanAssembler::add(const Packet& pkt, std::int64_t t_recv_ns) {
  ++counters_.packets_received;
  const bool dual = pkt.mode == ReturnMode::kDual;
  const std::uint32_t period_ns = packet_period_ns(pkt.mode);
  bool finished = false;

  // Timestamp step: duplicates and steps backwards are dropped; gaps are lost packets.
  std::uint32_t lost = 0;
  bool time_jump = false;
  if (have_prev_) {
    const std::uint32_t dt_us = (pkt.timestamp_us + kMicrosPerHour - prev_packet_us_) % kMicrosPerHour;
    if (dt_us == 0 || dt_us > kMicrosPerHour / 2) {
      counters_.count(hal::LidarDrop::kOutOfOrder);
      return false;
    }
    if (dt_us > cfg_.max_gap_us) {
      time_jump = true;
    } else {
      const double periods = static_cast<double>(dt_us) * 1000.0 / period_ns;
      if (periods > 1.5) {
        lost = static_cast<std::uint32_t>(std::lround(periods)) - 1U;
      }
    }
  }
  if (time_jump || (have_prev_ && pkt.mode != last_mode_)) {
    // Not one revolution any more (sensor restarted, mode changed): close what we have.
    finished = flush();
    have_prev_ = false;
  }
  have_prev_ = true;
  prev_packet_us_ = pkt.timestamp_us;
  last_mode_ = pkt.mode;

  // Packet-wide rotation rate in azimuth units per ns.
  const std::size_t last_block = dual ? kBlocks - 2 : kBlocks - 1;
  const std::uint32_t span_blocks =
      dual ? static_cast<std::uint32_t>(last_block / 2) : static_cast<std::uint32_t>(last_block);
  const std::int32_t az_span =
      (pkt.blocks[last_block].azimuth_cdeg + kAzimuthUnitsPerRev - pkt.blocks[0].azimuth_cdeg) % kAzimuthUnitsPerRev;
  const double rate = static_cast<double>(az_span) / (static_cast<double>(span_blocks) * kBlockDurationNs);
  rpm_ = rate * 1e9 * 60.0 / kAzimuthUnitsPerRev;

  hal::LidarScan* s = &scans_[cur_];
  if (lost > 0 && in_scan_) {
    counters_.lost_packets += lost;
    scan_lost_packets_ += lost;
    const std::uint32_t cols = lost * (dual ? 12U : 24U);
    if (s->append_invalid_columns(cols) < 0) {
      counters_.count(hal::LidarDrop::kColumnOverflow, cols);
    } else {
      counters_.lost_columns += cols;
      scan_lost_columns_ += cols;
    }
  }

  const std::size_t step = dual ? 2 : 1;
  const std::size_t pick = dual && cfg_.dual_pick == DualPick::kStrongest ? 1 : 0;
  bool wrapped_in_packet = false;
  bool used = false;
  for (std::size_t b = 0; b < kBlocks; b += step) {
    const Block& blk = pkt.blocks[b + pick];
    const std::uint32_t firing_block = static_cast<std::uint32_t>(b / step);
    for (std::uint32_t seq = 0; seq < 2; ++seq) {
      const std::uint32_t col_offset_ns = firing_offset_ns(firing_block, seq, 0);
      const std::int32_t az_col = static_cast<std::int32_t>(
          (pkt.blocks[b].azimuth_cdeg + static_cast<std::int32_t>(std::lround(rate * (kFiringSpacingNs * seq)))) %
          kAzimuthUnitsPerRev);
      const bool wrap = in_scan_ && s->columns() > 0 && prev_column_az_ - az_col > kHalfTurn;
      if (wrap) {
        if (wrapped_in_packet || finished) {
          counters_.count(hal::LidarDrop::kBadField);
          return finished;
        }
        wrapped_in_packet = true;
        finish_scan(true);
        finished = true;
        s = &scans_[cur_];
      }
      if (!in_scan_) {
        begin_scan(wrap, t_recv_ns, pkt.timestamp_us, col_offset_ns);
        s = &scans_[cur_];
      }
      if (!used) {
        used = true;
        ++scan_packets_;
      }
      prev_column_az_ = az_col;
      std::int64_t col = s->append_invalid_columns(1);
      if (col < 0) {
        // More columns than a revolution at min_rpm: the sensor slowed or stopped. Emit what we
        // have as partial rather than growing without end; one finished scan per packet at most.
        counters_.count(hal::LidarDrop::kColumnOverflow);
        if (finished) {
          return finished;
        }
        finish_scan(false);
        finished = true;
        begin_scan(false, t_recv_ns, pkt.timestamp_us, col_offset_ns);
        s = &scans_[cur_];
        ++scan_packets_;
        col = s->append_invalid_columns(1);
      }
      const std::size_t base = static_cast<std::size_t>(col) * kLasers;
      for (std::uint32_t l = 0; l < kLasers; ++l) {
        const std::size_t ch = seq * kLasers + l;
        const std::uint32_t t_ns = firing_offset_ns(firing_block, seq, l);
        const std::uint32_t t_off = offset_in_scan_ns(pkt.timestamp_us, t_ns);
        const std::size_t i = base + ring_of_laser_[l];
        const std::uint16_t d = blk.distance_2mm[ch];
        if (d == 0) {
          s->set_invalid(i, t_off);
          continue;
        }
        // The block azimuth is that of its first firing: advance by the time since then only.
        const std::uint32_t in_block_ns = firing_offset_ns(0, seq, l);
        const std::int32_t az = static_cast<std::int32_t>(
            (pkt.blocks[b].azimuth_cdeg + static_cast<std::int32_t>(std::lround(rate * in_block_ns))) %
            kAzimuthUnitsPerRev);
        const float r = static_cast<float>(d) * kDistanceUnitM;
        const float rxy = r * cos_vert_[l];
        const auto ai = static_cast<std::size_t>(az);
        s->set_point(i, Eigen::Vector3f(rxy * cos_az_[ai], -rxy * sin_az_[ai], r * sin_vert_[l]), r,
                     blk.reflectivity[ch], t_off);
      }
    }
  }
  if (used) {
    ++counters_.packets_decoded;
  }
  return finished;
}

}  // namespace saflip::drivers::velodyne
