#pragma once
// The simulated multirotor with its autopilot (DESIGN 7): it tracks the planner's position + yaw
// reference within speed, acceleration and yaw-rate limits, is pushed around by seeded wind
// gusts, and reports a noisy pose estimate - the role PX4/ArduPilot play on the real vehicle
// (replacing the paper's NMPC).
//
// Model: a cascaded controller (position P -> velocity PI with feed-forward and conditional
// integration -> acceleration clamped to accel_max) on a point mass. In calm air the vehicle
// accelerates exactly as commanded (the autopilot compensates its own drag); wind adds
// drag_per_s x wind, which it does not know and rejects only through the velocity integral.
// Wind is a mean plus an Ornstein-Uhlenbeck gust per axis (exact discretisation); the estimate
// is the truth plus a Gauss-Markov bias and white noise.
//
// Host code: no allocation after construction; O(1) per step; one thread.

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <string>

#include "saflip/core/pose.hpp"
#include "saflip/sim/common/random.hpp"

namespace saflip::sim {

struct VehicleLimits {
  double speed_max_mps = 4.0;  // horizontal
  double vertical_speed_max_mps = 2.0;
  double accel_max_mps2 = 2.0;
  double yaw_rate_max_rps = 45.0 * std::numbers::pi / 180.0;
};

struct TrackingGains {
  double position_per_s = 1.0;  // velocity setpoint per metre of position error
  double velocity_per_s = 3.0;  // acceleration per m/s of velocity error
  double velocity_integral_per_s2 = 1.5;
  double yaw_per_s = 2.0;  // yaw rate per radian of yaw error
};

struct WindParams {
  Eigen::Vector3d mean_mps = Eigen::Vector3d::Zero();
  double gust_std_mps = 0.0;  // per horizontal axis; vertical gusts are a third of it
  double gust_time_constant_s = 3.0;
  double drag_per_s = 0.3;  // acceleration per m/s of wind
  std::uint64_t seed = 1;
};

struct EstimateNoise {
  double position_std_m = 0.03;  // white
  double bias_std_m = 0.05;      // slowly wandering bias (Gauss-Markov), per axis
  double bias_time_constant_s = 30.0;
  double yaw_std_rad = 0.3 * std::numbers::pi / 180.0;
  std::uint64_t seed = 2;
};

struct VehicleParams {
  VehicleLimits limits;
  TrackingGains gains;
  WindParams wind;
  EstimateNoise noise;

  /// Why these parameters cannot fly, or empty when they can.
  [[nodiscard]] std::string validate() const;
};

struct VehicleState {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_map_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_map_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_map_mps2 = Eigen::Vector3d::Zero();  // last step's acceleration
  double yaw_rad = 0.0;
  double yaw_rate_rps = 0.0;
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();
};

class Multirotor {
 public:
  /// Starts hovering at `start` (reference = start) at time t0_ns. Parameters are used as given:
  /// check them with VehicleParams::validate() first.
  Multirotor(const VehicleParams& params, const core::ViewPose& start, std::int64_t t0_ns);

  /// The reference to track from now on (what the autopilot receives). O(1).
  void set_reference(const core::ViewPose& reference) { reference_ = reference; }
  [[nodiscard]] const core::ViewPose& reference() const { return reference_; }

  /// Advances by dt_ns (> 0; steps of 5-20 ms keep the model accurate). No allocation, O(1).
  void step(std::int64_t dt_ns);

  [[nodiscard]] const VehicleState& state() const { return state_; }
  [[nodiscard]] core::ViewPose true_view_pose() const { return {state_.p_map_m, state_.yaw_rad}; }
  [[nodiscard]] core::Pose true_pose() const { return true_view_pose().to_pose(); }
  /// The autopilot's estimate at the current time (drawn once per step). O(1).
  [[nodiscard]] const core::ViewPose& estimate() const { return estimate_; }

 private:
  void update_wind(double dt_s);
  void update_estimate(double dt_s);

  VehicleParams params_;
  VehicleState state_;
  core::ViewPose reference_;
  core::ViewPose estimate_;
  Eigen::Vector3d integral_mps2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_sp_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_mps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_m_ = Eigen::Vector3d::Zero();
  Rng wind_rng_;
  Rng noise_rng_;
};

}  // namespace saflip::sim
