#include "saflip/ouster/ouster_scan.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "saflip/lidar/bytes.hpp"

namespace saflip::drivers::ouster {

bool ScanAssembler::init(const SensorInfo& info, const char*& what) {
  if (!validate(info, what)) {
    return false;
  }
  info_ = info;
  fmt_ = packet_format(info.profile, info.pixels_per_column, info.columns_per_packet);
  order_ = beam_order(info);
  const std::uint32_t n = info.pixels_per_column;
  const std::uint32_t w = info.columns_per_frame;
  for (auto& s : scans_) {
    s.init(n, w);
    s.reset(n);
  }
  cos_enc_.resize(w);
  sin_enc_.resize(w);
  for (std::uint32_t c = 0; c < w; ++c) {
    const double th = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(c) / w);
    cos_enc_[c] = static_cast<float>(std::cos(th));
    sin_enc_[c] = static_cast<float>(std::sin(th));
  }
  const auto& t = info.lidar_to_sensor_transform;
  for (Eigen::Index r = 0; r < 3; ++r) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      rot_(r, c) = static_cast<float>(t[static_cast<std::size_t>(4 * r + c)]);
    }
    trans_mm_[r] = static_cast<float>(t[static_cast<std::size_t>(4 * r + 3)]);
  }
  n_mm_ = static_cast<float>(info.lidar_origin_to_beam_origin_mm);
  // With ce = cos(theta_e), se = sin(theta_e), ca/sa = cos/sin(theta_a), cl/sl = cos/sin(phi):
  //   x = (r-n) cl (ce ca - se sa) + n ce,  y = (r-n) cl (se ca + ce sa) + n se,  z = (r-n) sl
  // so p = (r-n) [ce (cl ca, cl sa, 0) + se (-cl sa, cl ca, 0) + (0, 0, sl)] + n (ce, se, 0); after
  // p_sensor = R p + t (mm -> m) everything but (r-n) is a per-beam or per-column constant.
  const Eigen::Matrix3d rot_m = rot_.cast<double>() * 1e-3;
  beams_.resize(n);
  for (std::uint32_t b = 0; b < n; ++b) {
    const double ta = -2.0 * std::numbers::pi * info.beam_azimuth_deg[b] / 360.0;
    const double phi = 2.0 * std::numbers::pi * info.beam_altitude_deg[b] / 360.0;
    const double ca = std::cos(ta), sa = std::sin(ta), cl = std::cos(phi), sl = std::sin(phi);
    beams_[b].u = (rot_m * Eigen::Vector3d(cl * ca, cl * sa, 0)).cast<float>();
    beams_[b].v = (rot_m * Eigen::Vector3d(-cl * sa, cl * ca, 0)).cast<float>();
    beams_[b].w = (rot_m * Eigen::Vector3d(0, 0, sl)).cast<float>();
    beams_[b].ring = order_.ring_of_beam[b];
  }
  offset_m_.resize(w);
  const double n_mm = info.lidar_origin_to_beam_origin_mm;
  for (std::uint32_t c = 0; c < w; ++c) {
    const double th = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(c) / w);
    const Eigen::Vector3d o =
        rot_m * Eigen::Vector3d(n_mm * std::cos(th), n_mm * std::sin(th), 0) + trans_mm_.cast<double>() * 1e-3;
    offset_m_[c] = o.cast<float>();
  }
  received_.assign(w, 0);
  window_columns_ = info.column_window_first <= info.column_window_last
                        ? info.column_window_last - info.column_window_first + 1
                        : w - info.column_window_first + info.column_window_last + 1;
  reset();
  return true;
}

void ScanAssembler::reset() {
  counters_ = {};
  in_scan_ = have_emitted_ = false;
  sequence_ = 0;
}

bool ScanAssembler::in_window(std::uint32_t c) const {
  return info_.column_window_first <= info_.column_window_last
             ? c >= info_.column_window_first && c <= info_.column_window_last
             : c >= info_.column_window_first || c <= info_.column_window_last;
}

namespace {

// One point by the regrouped formula (see init). Inline: it runs for every point of every packet.
inline Eigen::Vector3f beam_point_m(float ce, float se, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
                                    const Eigen::Vector3f& w, const Eigen::Vector3f& offset_m, float along_mm) {
  return along_mm * (ce * u + se * v + w) + offset_m;
}

}  // namespace

Eigen::Vector3f ScanAssembler::point_m(std::uint32_t beam, std::uint32_t column, std::uint32_t range_mm) const {
  const Beam& b = beams_[beam];
  return beam_point_m(cos_enc_[column], sin_enc_[column], b.u, b.v, b.w, offset_m_[column],
                      static_cast<float>(range_mm) - n_mm_);
}

void ScanAssembler::begin_scan(std::uint16_t frame_id, std::int64_t t_recv_ns) {
  hal::LidarScan& s = scans_[cur_];
  s.reset(info_.pixels_per_column);
  // Columns are written as they arrive; finish_scan() invalidates the ones that never did, so a
  // frame costs no full-grid pass.
  s.set_columns_unfilled(info_.columns_per_frame);
  s.meta.t_ns = t_recv_ns;
  s.meta.frame_id = frame_id;
  std::fill(received_.begin(), received_.end(), std::uint8_t{0});
  received_count_ = 0;
  packets_ = 0;
  frame_id_ = frame_id;
  first_ts_ns_ = 0;
  have_first_ts_ = false;
  in_scan_ = true;
}

void ScanAssembler::finish_scan() {
  hal::LidarScan& s = scans_[cur_];
  const std::uint32_t lost = window_columns_ - received_count_;
  for (std::uint32_t c = 0; c < info_.columns_per_frame; ++c) {
    if (received_[c] == 0) {
      s.invalidate_column(c);
    }
  }
  s.meta.sequence = sequence_++;
  s.meta.packets_used = packets_;
  s.meta.lost_columns = lost;
  s.meta.lost_packets = (lost + fmt_.columns_per_packet - 1) / fmt_.columns_per_packet;
  s.meta.complete = lost == 0;
  counters_.lost_columns += lost;
  counters_.lost_packets += s.meta.lost_packets;
  if (s.meta.complete) {
    ++counters_.scans_complete;
  } else {
    ++counters_.scans_partial;
  }
  have_emitted_ = true;
  last_emitted_frame_ = frame_id_;
  done_ = cur_;
  cur_ = 1 - cur_;
  in_scan_ = false;
}

bool ScanAssembler::flush() {
  if (!in_scan_) {
    return false;
  }
  finish_scan();
  return true;
}

bool ScanAssembler::add(std::span<const std::uint8_t> payload, std::int64_t t_recv_ns) {
  ++counters_.packets_received;
  PacketView view;
  hal::LidarDrop why{};
  if (!view.bind(payload, fmt_, why)) {
    counters_.count(why);
    return false;
  }
  if ((info_.serial != 0 && view.serial() != 0 && view.serial() != info_.serial) ||
      (info_.init_id != 0 && view.init_id() != 0 && view.init_id() != info_.init_id)) {
    counters_.count(hal::LidarDrop::kWrongModel);  // another sensor (or re-initialised) on this port
    return false;
  }
  const std::uint16_t frame = view.frame_id();
  for (std::uint32_t c = 0; c < fmt_.columns_per_packet; ++c) {
    const ColumnFields col = view.column(c);
    if (col.measurement_id >= info_.columns_per_frame || col.frame_id != frame) {
      counters_.count(hal::LidarDrop::kBadField);
      return false;
    }
  }
  if (have_emitted_ && frame == last_emitted_frame_ && !(in_scan_ && frame == frame_id_)) {
    counters_.count(hal::LidarDrop::kOutOfOrder);
    return false;
  }
  bool finished = false;
  if (in_scan_ && frame != frame_id_) {
    finish_scan();
    finished = true;
  }
  if (!in_scan_) {
    begin_scan(frame, t_recv_ns);
  }
  hal::LidarScan& s = scans_[cur_];
  const std::uint32_t n = info_.pixels_per_column;
  const std::uint32_t range_mask = info_.profile == Profile::kLegacy ? 0xFFFFFU : 0x7FFFFU;
  bool used = false;
  for (std::uint32_t c = 0; c < fmt_.columns_per_packet; ++c) {
    const ColumnFields col = view.column(c);
    const std::uint32_t m = col.measurement_id;
    if (received_[m] != 0) {
      counters_.count(hal::LidarDrop::kOutOfOrder);  // duplicate column
      continue;
    }
    received_[m] = 1;
    used = true;
    if (in_window(m)) {
      ++received_count_;
    }
    if (!have_first_ts_) {
      have_first_ts_ = true;
      first_ts_ns_ = col.timestamp_ns;
      s.meta.sensor_time_ns = static_cast<std::int64_t>(col.timestamp_ns & 0x7FFFFFFFFFFFFFFFULL);
    }
    const std::uint64_t dt = col.timestamp_ns > first_ts_ns_ ? col.timestamp_ns - first_ts_ns_ : 0;
    const std::uint32_t t_off = dt > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(dt);
    const std::size_t base = static_cast<std::size_t>(m) * n;
    if (!col.valid) {
      counters_.count(hal::LidarDrop::kInvalidColumn);
      for (std::uint32_t r = 0; r < n; ++r) {
        s.set_invalid(base + r, t_off);
      }
      continue;
    }
    // Hot loop: read range and reflectivity straight from the pixel bytes; locals keep the tables
    // out of reach of the scan's float stores (no reloads for possible aliasing).
    const std::uint8_t* px = payload.data() + fmt_.header_bytes + c * fmt_.column_bytes + fmt_.column_header_bytes;
    const float ce = cos_enc_[m];
    const float se = sin_enc_[m];
    const float n_mm = n_mm_;
    const Eigen::Vector3f offset = offset_m_[m];
    const Beam* beams = beams_.data();
    const hal::LidarScan::RawPoints out = s.raw_points();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::uint32_t b = 0; b < n; ++b, px += 12) {
      const std::uint32_t mm = lidar::le32(px) & range_mask;
      const Beam& bm = beams[b];
      const std::size_t i = base + bm.ring;
      out.t_offset_ns[i] = t_off;
      if (mm == 0) {
        out.xyz_m[i] = Eigen::Vector3f(nan, nan, nan);
        out.range_m[i] = 0.0F;
        out.intensity[i] = 0;
        out.valid[i] = 0;
        continue;
      }
      const auto r = static_cast<float>(mm);
      out.xyz_m[i] = beam_point_m(ce, se, bm.u, bm.v, bm.w, offset, r - n_mm);
      out.range_m[i] = r * 1e-3F;
      out.intensity[i] = px[4];
      out.valid[i] = 1;
    }
  }
  if (used) {
    ++packets_;
    ++counters_.packets_decoded;
  }
  if (received_count_ == window_columns_) {
    if (finished) {
      // Two scans ended by one packet only when the window is a single packet wide: keep the
      // newer one in progress; it ends with the next frame change.
      return true;
    }
    finish_scan();
    finished = true;
  }
  return finished;
}

}  // namespace saflip::drivers::ouster
