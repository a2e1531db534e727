#include "saflip/core/scan_deskew.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saflip::core {
namespace {

constexpr double kSecondsPerNs = 1e-9;

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

}  // namespace

bool ScanDeskew::init(const DeskewParams& params, const Transform& T_base_sensor) {
  if (params.rate_capacity == 0 || params.knot_step_ns <= 0 || params.max_rate_gap_ns <= 0 ||
      params.max_window_ns < params.knot_step_ns || !finite(params.gyro_bias_rad_s) ||
      !T_base_sensor.matrix().allFinite()) {
    return false;
  }
  params_ = params;
  R_bs_ = T_base_sensor.linear();
  t_bs_ = T_base_sensor.translation();
  rates_.assign(params.rate_capacity, Rate{});
  const auto knots = static_cast<std::size_t>(params.max_window_ns / params.knot_step_ns) + 2;
  knots_.assign(knots, Knot{});
  rotations_.assign(knots, Eigen::Matrix3d::Identity());
  clear_rates();
  counters_ = {};
  return true;
}

const ScanDeskew::Rate& ScanDeskew::rate(std::size_t i) const {
  return rates_[(rate_head_ + i) % rates_.size()];
}

bool ScanDeskew::add_rate(std::int64_t t_ns, const Eigen::Vector3d& omega_base_rad_s) {
  if (!finite(omega_base_rad_s)) {
    ++counters_.rates_non_finite;
    return false;
  }
  const Eigen::Vector3d omega = omega_base_rad_s - params_.gyro_bias_rad_s;
  if (rate_count_ > 0) {
    const std::size_t newest = (rate_head_ + rate_count_ - 1) % rates_.size();
    if (t_ns < rates_[newest].t_ns) {
      ++counters_.rates_out_of_order;
      return false;
    }
    if (t_ns == rates_[newest].t_ns) {
      rates_[newest].omega_rad_s = omega;  // the later reading of the same instant is the fresher
      return true;
    }
  }
  if (rate_count_ == rates_.size()) {
    rate_head_ = (rate_head_ + 1) % rates_.size();  // full: drop the oldest
    --rate_count_;
  }
  rates_[(rate_head_ + rate_count_) % rates_.size()] = Rate{t_ns, omega};
  ++rate_count_;
  return true;
}

std::size_t ScanDeskew::covering(std::int64_t t_ns) const {
  // First sample stamped after t: stamps strictly increase, so binary search over the ring.
  std::size_t lo = 0;
  std::size_t hi = rate_count_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (rate(mid).t_ns <= t_ns) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

bool ScanDeskew::covers(std::int64_t ta_ns, std::int64_t tb_ns) const {
  // Every instant of [ta, tb] takes its rate from the first sample stamped at or after it (or
  // from the newest, held): that sample must be within max_rate_gap_ns of the instant.
  if (rate_count_ == 0) {
    return false;
  }
  std::int64_t prev = ta_ns;
  for (std::size_t j = covering(ta_ns); j < rate_count_; ++j) {
    const std::int64_t s = rate(j).t_ns;
    if (s - prev > params_.max_rate_gap_ns) {
      return false;
    }
    if (s >= tb_ns) {
      return true;
    }
    prev = s;
  }
  return tb_ns - rate(rate_count_ - 1).t_ns <= params_.max_rate_gap_ns;
}

Eigen::Matrix3d ScanDeskew::integrate(std::int64_t ta_ns, std::int64_t tb_ns, std::size_t& cursor) const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  std::int64_t t = ta_ns;
  while (t < tb_ns) {
    // The instants just after t are covered by the first sample stamped after t.
    while (cursor < rate_count_ && rate(cursor).t_ns <= t) {
      ++cursor;
    }
    const bool held = cursor == rate_count_;
    const std::int64_t end = held ? tb_ns : std::min(rate(cursor).t_ns, tb_ns);
    const Eigen::Vector3d& omega = held ? rate(rate_count_ - 1).omega_rad_s : rate(cursor).omega_rad_s;
    const Eigen::Vector3d phi = omega * (static_cast<double>(end - t) * kSecondsPerNs);
    const double angle = phi.norm();
    if (angle > 0.0) {
      R = R * Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
    }
    t = end;
  }
  return R;
}

DeskewResult ScanDeskew::deskew(const DeskewPoints& points, const DeskewMotion& motion) {
  const std::size_t n = points.xyz_sensor_m.size();
  if (points.t_offset_ns.size() != n || points.valid.size() != n) {
    ++counters_.scans_bad_motion;  // a caller's slip, not a scan to move: refuse it visibly
    return DeskewResult::kBadMotion;
  }
  std::uint32_t off_min = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t off_max = 0;
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (points.valid[i] != 0) {
      off_min = std::min(off_min, points.t_offset_ns[i]);
      off_max = std::max(off_max, points.t_offset_ns[i]);
      ++valid;
    }
  }
  if (valid == 0) {
    return DeskewResult::kEmpty;
  }
  if (off_max == 0) {
    ++counters_.scans_without_time_offsets;
    return DeskewResult::kNoTimeOffsets;
  }
  const std::int64_t t_first = points.t0_ns + off_min;
  const std::int64_t t_last = points.t0_ns + off_max;
  const std::int64_t ta = std::min(t_first, motion.t_ref_ns);
  const std::int64_t tb = std::max(t_last, motion.t_ref_ns);
  if (!finite(motion.v_map_m_s) || !motion.q_map_base.coeffs().allFinite() || motion.q_map_base.norm() < 0.5 ||
      tb - ta > params_.max_window_ns) {
    ++counters_.scans_bad_motion;
    return DeskewResult::kBadMotion;
  }
  if (!covers(ta, tb)) {
    ++counters_.scans_without_rates;
    return DeskewResult::kNoRates;
  }

  // Body rotation since ta at every knot, then at t_ref.
  const std::int64_t h = params_.knot_step_ns;
  const std::int64_t knots = std::max<std::int64_t>(1, (tb - ta + h - 1) / h);  // intervals
  std::size_t cursor = covering(ta);
  rotations_[0].setIdentity();
  for (std::int64_t k = 1; k <= knots; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    rotations_[ku] = rotations_[ku - 1] * integrate(ta + (k - 1) * h, ta + k * h, cursor);
  }
  const std::int64_t k_ref = std::min((motion.t_ref_ns - ta) / h, knots);
  std::size_t ref_cursor = covering(ta + k_ref * h);
  const Eigen::Matrix3d R_ref =
      rotations_[static_cast<std::size_t>(k_ref)] * integrate(ta + k_ref * h, motion.t_ref_ns, ref_cursor);

  // Per knot: the sensor-frame transform from the knot's time to t_ref (header comment).
  const Eigen::Matrix3d R_sb = R_bs_.transpose();
  const Eigen::Vector3d t_sb = -(R_sb * t_bs_);
  const Eigen::Matrix3d R_ref_t = R_ref.transpose();
  for (std::int64_t k = 0; k <= knots; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Eigen::Matrix3d dR = R_ref_t * rotations_[ku];
    const Eigen::Matrix3d A = R_sb * dR * R_bs_;
    const Eigen::Vector3d c = R_sb * (dR * t_bs_) + t_sb;
    for (Eigen::Index r = 0; r < 3; ++r) {
      const auto row = static_cast<std::size_t>(4 * r);
      for (Eigen::Index col = 0; col < 3; ++col) {
        knots_[ku].m[row + static_cast<std::size_t>(col)] = static_cast<float>(A(r, col));
      }
      knots_[ku].m[row + 3] = static_cast<float>(c(r));
    }
  }
  for (std::int64_t k = 0; k < knots; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    for (std::size_t j = 0; j < 12; ++j) {
      knots_[ku].dm[j] = knots_[ku + 1].m[j] - knots_[ku].m[j];
    }
  }
  const Eigen::Vector3d u_d = R_sb * (motion.q_map_base.normalized().conjugate() * motion.v_map_m_s);  // sensor m/s
  const std::array<float, 3> u{static_cast<float>(u_d.x()), static_cast<float>(u_d.y()), static_cast<float>(u_d.z())};

  const double inv_h = 1.0 / static_cast<double>(h);
  const std::int64_t t0_from_ta = points.t0_ns - ta;
  const std::int64_t t0_from_ref = points.t0_ns - motion.t_ref_ns;
  const auto last_interval = static_cast<std::size_t>(knots - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (points.valid[i] == 0) {
      continue;
    }
    const std::int64_t off = points.t_offset_ns[i];
    const double knot_pos = static_cast<double>(t0_from_ta + off) * inv_h;
    const std::size_t k = std::min(static_cast<std::size_t>(knot_pos), last_interval);
    const auto f = static_cast<float>(std::clamp(knot_pos - static_cast<double>(k), 0.0, 1.0));
    const auto dt_s = static_cast<float>(static_cast<double>(t0_from_ref + off) * kSecondsPerNs);
    const std::array<float, 12>& m = knots_[k].m;
    const std::array<float, 12>& dm = knots_[k].dm;
    Eigen::Vector3f& p = points.xyz_sensor_m[i];
    const float x = p.x();
    const float y = p.y();
    const float z = p.z();
    const auto row = [&](std::size_t b) {
      return (m[b] + f * dm[b]) * x + (m[b + 1] + f * dm[b + 1]) * y + (m[b + 2] + f * dm[b + 2]) * z +
             (m[b + 3] + f * dm[b + 3]);
    };
    const float qx = row(0) + dt_s * u[0];
    const float qy = row(4) + dt_s * u[1];
    const float qz = row(8) + dt_s * u[2];
    p.x() = qx;
    p.y() = qy;
    p.z() = qz;
  }
  ++counters_.scans_deskewed;
  return DeskewResult::kDeskewed;
}

}  // namespace saflip::core
