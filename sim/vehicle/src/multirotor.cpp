#include "saflip/sim/vehicle/multirotor.hpp"

#include <algorithm>
#include <cmath>

namespace saflip::sim {
namespace {

// Scales the horizontal part of v to at most h_max and clamps the vertical part to v_max.
Eigen::Vector3d limit(const Eigen::Vector3d& v, double h_max, double v_max) {
  Eigen::Vector3d out = v;
  const double h = std::hypot(v.x(), v.y());
  if (h > h_max && h > 0.0) {
    out.x() *= h_max / h;
    out.y() *= h_max / h;
  }
  out.z() = std::clamp(v.z(), -v_max, v_max);
  return out;
}

Eigen::Vector3d clamp_norm(const Eigen::Vector3d& v, double max) {
  const double n = v.norm();
  return n > max && n > 0.0 ? Eigen::Vector3d(v * (max / n)) : v;
}

// One exact step of an Ornstein-Uhlenbeck process of stationary std `sigma` and time constant tau.
double ou_step(double x, double sigma, double tau, double dt, Rng& rng) {
  if (!(sigma > 0.0)) {
    return 0.0;
  }
  const double phi = std::exp(-dt / tau);
  return x * phi + sigma * std::sqrt(1.0 - phi * phi) * rng.normal();
}

}  // namespace

std::string VehicleParams::validate() const {
  if (!(limits.speed_max_mps > 0.0)) {
    return "speed_max_mps must be > 0";
  }
  if (!(limits.vertical_speed_max_mps > 0.0)) {
    return "vertical_speed_max_mps must be > 0";
  }
  if (!(limits.accel_max_mps2 > 0.0)) {
    return "accel_max_mps2 must be > 0";
  }
  if (!(limits.yaw_rate_max_rps > 0.0)) {
    return "yaw_rate_max_rps must be > 0";
  }
  if (!(gains.position_per_s > 0.0) || !(gains.velocity_per_s > 0.0) || !(gains.yaw_per_s > 0.0) ||
      !(gains.velocity_integral_per_s2 >= 0.0)) {
    return "tracking gains must be > 0 (integral >= 0)";
  }
  if (!wind.mean_mps.allFinite() || !(wind.gust_std_mps >= 0.0) || !(wind.gust_time_constant_s > 0.0) ||
      !(wind.drag_per_s >= 0.0)) {
    return "wind: mean must be finite, gust_std_mps >= 0, gust_time_constant_s > 0, drag_per_s >= 0";
  }
  if (!(noise.position_std_m >= 0.0) || !(noise.bias_std_m >= 0.0) || !(noise.bias_time_constant_s > 0.0) ||
      !(noise.yaw_std_rad >= 0.0)) {
    return "estimate noise: standard deviations must be >= 0 and bias_time_constant_s > 0";
  }
  return {};
}

Multirotor::Multirotor(const VehicleParams& params, const core::ViewPose& start, std::int64_t t0_ns)
    : params_(params), reference_(start), estimate_(start), wind_rng_(params.wind.seed), noise_rng_(params.noise.seed) {
  state_.t_ns = t0_ns;
  state_.p_map_m = start.p_map_m;
  state_.yaw_rad = start.yaw_rad;
  state_.wind_mps = params_.wind.mean_mps;
}

void Multirotor::update_wind(double dt) {
  const WindParams& w = params_.wind;
  gust_mps_.x() = ou_step(gust_mps_.x(), w.gust_std_mps, w.gust_time_constant_s, dt, wind_rng_);
  gust_mps_.y() = ou_step(gust_mps_.y(), w.gust_std_mps, w.gust_time_constant_s, dt, wind_rng_);
  gust_mps_.z() = ou_step(gust_mps_.z(), w.gust_std_mps / 3.0, w.gust_time_constant_s, dt, wind_rng_);
  state_.wind_mps = w.mean_mps + gust_mps_;
}

void Multirotor::update_estimate(double dt) {
  const EstimateNoise& n = params_.noise;
  for (int i = 0; i < 3; ++i) {
    bias_m_[i] = ou_step(bias_m_[i], n.bias_std_m, n.bias_time_constant_s, dt, noise_rng_);
  }
  Eigen::Vector3d white(noise_rng_.normal(), noise_rng_.normal(), noise_rng_.normal());
  estimate_.p_map_m = state_.p_map_m + bias_m_ + white * n.position_std_m;
  estimate_.yaw_rad = core::wrap_pi(state_.yaw_rad + n.yaw_std_rad * noise_rng_.normal());
}

void Multirotor::step(std::int64_t dt_ns) {
  if (dt_ns <= 0) {
    return;
  }
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  const VehicleLimits& lim = params_.limits;
  const TrackingGains& k = params_.gains;
  update_wind(dt);

  // Position loop: a velocity setpoint that also never exceeds the speed from which the vehicle
  // can still stop at the reference (so it arrives without overshoot from any distance).
  const Eigen::Vector3d e = reference_.p_map_m - state_.p_map_m;
  const double dist = e.norm();
  Eigen::Vector3d v_sp = e * k.position_per_s;
  const double v_stop = std::sqrt(2.0 * 0.8 * lim.accel_max_mps2 * dist);
  v_sp = clamp_norm(v_sp, v_stop);
  v_sp = limit(v_sp, lim.speed_max_mps, lim.vertical_speed_max_mps);

  // Velocity loop: the setpoint's rate of change as feed-forward (so braking follows the stop
  // profile without lag), PI on the error with conditional integration (no wind-up while the
  // acceleration saturates).
  const Eigen::Vector3d a_ff = (v_sp - v_sp_prev_) / dt;
  v_sp_prev_ = v_sp;
  const Eigen::Vector3d ev = v_sp - state_.v_map_mps;
  const Eigen::Vector3d a_unsat = a_ff + ev * k.velocity_per_s + integral_mps2_;
  const Eigen::Vector3d a_cmd = clamp_norm(a_unsat, lim.accel_max_mps2);
  if (a_unsat.norm() <= lim.accel_max_mps2) {
    integral_mps2_ = clamp_norm(integral_mps2_ + ev * (k.velocity_integral_per_s2 * dt), lim.accel_max_mps2);
  }
  const Eigen::Vector3d a = a_cmd + params_.wind.drag_per_s * state_.wind_mps;
  state_.a_map_mps2 = a;
  state_.v_map_mps += a * dt;  // semi-implicit Euler: position uses the new velocity
  state_.p_map_m += state_.v_map_mps * dt;

  const double yaw_err = core::wrap_pi(reference_.yaw_rad - state_.yaw_rad);
  state_.yaw_rate_rps = std::clamp(k.yaw_per_s * yaw_err, -lim.yaw_rate_max_rps, lim.yaw_rate_max_rps);
  // Never step past the reference yaw within one step.
  const double dyaw = std::abs(state_.yaw_rate_rps * dt) > std::abs(yaw_err) ? yaw_err : state_.yaw_rate_rps * dt;
  state_.yaw_rad = core::wrap_pi(state_.yaw_rad + dyaw);
  state_.t_ns += dt_ns;
  update_estimate(dt);
}

}  // namespace saflip::sim
