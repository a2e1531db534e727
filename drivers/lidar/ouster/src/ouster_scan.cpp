#include "saflip/ouster/ouster_scan.hpp"

#include <bit>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cmath>
#include <limits>
#include <numbers>

#include "saflip/lidar/bytes.hpp"

namespace saflip::drivers::ouster {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "decode_column writes points as packed floats");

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
  for (auto& a : ring_axes_) {
    a.resize(n);
  }
  for (std::uint32_t b = 0; b < n; ++b) {
    const double ta = -2.0 * std::numbers::pi * info.beam_azimuth_deg[b] / 360.0;
    const double phi = 2.0 * std::numbers::pi * info.beam_altitude_deg[b] / 360.0;
    const double ca = std::cos(ta), sa = std::sin(ta), cl = std::cos(phi), sl = std::sin(phi);
    const Eigen::Vector3f u_m = (rot_m * Eigen::Vector3d(cl * ca, cl * sa, 0)).cast<float>();
    const Eigen::Vector3f v_m = (rot_m * Eigen::Vector3d(-cl * sa, cl * ca, 0)).cast<float>();
    const Eigen::Vector3f w_m = (rot_m * Eigen::Vector3d(0, 0, sl)).cast<float>();
    const std::uint32_t r = order_.ring_of_beam[b];
    for (Eigen::Index k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(k);
      ring_axes_[kUx + i][r] = u_m[k];
      ring_axes_[kVx + i][r] = v_m[k];
      ring_axes_[kWx + i][r] = w_m[k];
    }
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

// One point by the regrouped formula (see init), one axis. Inline: it runs three times for every
// point of every packet; the same operations in the same order as point_m, so both agree bit for
// bit (the golden tests compare decoded scans byte by byte).
inline float axis_m(float ce, float se, float u, float v, float w, float offset_m, float along_mm) {
  return along_mm * (ce * u + se * v + w) + offset_m;
}

}  // namespace

Eigen::Vector3f ScanAssembler::point_m(std::uint32_t beam, std::uint32_t column, std::uint32_t range_mm) const {
  const std::uint32_t r = order_.ring_of_beam[beam];
  const float ce = cos_enc_[column];
  const float se = sin_enc_[column];
  const Eigen::Vector3f& o = offset_m_[column];
  const float along = static_cast<float>(range_mm) - n_mm_;
  Eigen::Vector3f p;
  for (Eigen::Index k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    p[k] = axis_m(ce, se, ring_axes_[kUx + i][r], ring_axes_[kVx + i][r], ring_axes_[kWx + i][r], o[k], along);
  }
  return p;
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

void ScanAssembler::decode_column(const std::uint8_t* pixels, const std::uint8_t* next_column, std::uint32_t m,
                                  std::uint32_t range_mask, std::uint32_t t_off, const hal::LidarScan::RawPoints& out,
                                  std::size_t base) {
  // The hot loop (every point of every packet), in passes over the column's rings so that the
  // arithmetic runs on whole SIMD registers: (1) read range and reflectivity from the pixel
  // bytes into ring order, (2) each axis of the points by the regrouped formula over arrays, a
  // no-return adding NaN instead of -0 (the one addend that leaves every float as it is, so no
  // branch), (3) range, intensity, valid and time, (4) interleave x, y, z into the scan. The
  // intermediate arrays are preallocated scratch (scratch_), one column long.
  const std::uint32_t n = info_.pixels_per_column;
  // Signed: a range is at most 20 bits, and int -> float converts in one SIMD instruction where
  // unsigned -> float needs a branch (x86 before AVX-512), which would stop the vectoriser.
  std::int32_t* mm = scratch_.range_mm.data();
  std::uint8_t* refl = scratch_.reflectivity.data();
  // In beam (byte) order: the packet streams in from memory front to back, which the hardware
  // prefetcher follows; the scattered writes land in the scratch, which is in L1.
  const std::uint8_t* ring_of_beam = order_.ring_of_beam.data();
  const std::uint8_t* p = pixels;
  // The packet's next column is on its way from memory while this one computes.
  if (next_column != nullptr) {
    for (std::size_t off = 0; off < fmt_.column_bytes; off += 64) {
      __builtin_prefetch(next_column + off);
    }
  }
  for (std::uint32_t b = 0; b < n; ++b, p += 12) {
    const std::uint32_t r = ring_of_beam[b];
    mm[r] = static_cast<std::int32_t>(lidar::le32(p) & range_mask);
    refl[r] = p[4];
  }
  const float ce = cos_enc_[m];
  const float se = sin_enc_[m];
  const float n_mm = n_mm_;
  // The addend, as bits: -0 for a return, quiet NaN for none (integer arithmetic, no branch).
  constexpr std::uint32_t kNanBits = 0x7FC00000U;
  constexpr std::uint32_t kMinusZeroBits = 0x80000000U;
  std::array<float*, 3> xyz = {scratch_.x_m.data(), scratch_.y_m.data(), scratch_.z_m.data()};
  for (std::size_t k = 0; k < 3; ++k) {
    const float* u = ring_axes_[kUx + k].data();
    const float* v = ring_axes_[kVx + k].data();
    const float* w = ring_axes_[kWx + k].data();
    const float o = offset_m_[m][static_cast<Eigen::Index>(k)];
    float* axis = xyz[k];
    for (std::uint32_t r = 0; r < n; ++r) {
      const auto rf = static_cast<float>(mm[r]);
      const std::uint32_t hit_mask = 0U - static_cast<std::uint32_t>(mm[r] != 0);
      const float addend = std::bit_cast<float>(kNanBits ^ ((kNanBits ^ kMinusZeroBits) & hit_mask));
      axis[r] = axis_m(ce, se, u[r], v[r], w[r], o, rf - n_mm) + addend;
    }
  }
  float* range = out.range_m + base;
  std::uint16_t* intensity = out.intensity + base;
  std::uint8_t* valid = out.valid + base;
  for (std::uint32_t r = 0; r < n; ++r) {
    const auto hit = static_cast<std::uint8_t>(mm[r] != 0);
    range[r] = static_cast<float>(mm[r]) * 1e-3F;  // 0 for no return
    intensity[r] = static_cast<std::uint16_t>(refl[r] * hit);
    valid[r] = hit;
  }
  std::fill_n(out.t_offset_ns + base, n, t_off);
  // Eigen::Vector3f is three packed floats (static_assert above): interleave x, y, z as floats,
  // four points (three registers) at a time where SSE2 is there (every x86-64).
  float* points = out.xyz_m[base].data();
  const float* x = xyz[0];
  const float* y = xyz[1];
  const float* z = xyz[2];
  const std::size_t count = n;
  std::size_t r = 0;
#if defined(__SSE2__)
  for (; r + 4 <= count; r += 4) {
    const __m128 vx = _mm_loadu_ps(x + r);  // x0 x1 x2 x3
    const __m128 vy = _mm_loadu_ps(y + r);
    const __m128 vz = _mm_loadu_ps(z + r);
    const __m128 xy_lo = _mm_unpacklo_ps(vx, vy);  // x0 y0 x1 y1
    const __m128 xy_hi = _mm_unpackhi_ps(vx, vy);  // x2 y2 x3 y3
    // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
    const __m128 a = _mm_shuffle_ps(xy_lo, _mm_shuffle_ps(vz, xy_lo, _MM_SHUFFLE(2, 2, 0, 0)),
                                    _MM_SHUFFLE(2, 0, 1, 0));  // x0 y0 z0 x1
    const __m128 b = _mm_shuffle_ps(_mm_shuffle_ps(xy_lo, vz, _MM_SHUFFLE(1, 1, 3, 3)), xy_hi,
                                    _MM_SHUFFLE(1, 0, 2, 0));  // y1 z1 x2 y2
    const __m128 c =
        _mm_shuffle_ps(_mm_shuffle_ps(vz, xy_hi, _MM_SHUFFLE(2, 2, 2, 2)),
                       _mm_shuffle_ps(xy_hi, vz, _MM_SHUFFLE(3, 3, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));  // z2 x3 y3 z3
    _mm_storeu_ps(points + 3 * r, a);
    _mm_storeu_ps(points + 3 * r + 4, b);
    _mm_storeu_ps(points + 3 * r + 8, c);
  }
#endif
  for (; r < count; ++r) {
    points[3 * r] = x[r];
    points[3 * r + 1] = y[r];
    points[3 * r + 2] = z[r];
  }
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
    const std::uint8_t* column = payload.data() + fmt_.header_bytes + c * fmt_.column_bytes;
    decode_column(column + fmt_.column_header_bytes,
                  c + 1 < fmt_.columns_per_packet ? column + fmt_.column_bytes : nullptr, m, range_mask, t_off,
                  s.raw_points(), base);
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
