#include "saflip/sim/run/sim_clock.hpp"

#include <algorithm>

namespace saflip::sim {

SimClock::SimClock(SimRig& rig, SimObserver& observer, std::int64_t t_end_ns)
    : rig_(rig), observer_(observer), t_end_ns_(t_end_ns) {
  lidar_track_.reserve(64);
  lidar_track_.push_back({t_ns_, rig_.vehicle->true_view_pose()});
}

void SimClock::step() {
  rig_.vehicle->step(kVehicleStepNs);
  t_ns_ += kVehicleStepNs;
  lidar_track_.push_back({t_ns_, rig_.vehicle->true_view_pose()});
  rig_.can_bus->b().set_time(t_ns_);  // before the IMU sends: its frames arrive now
  rig_.imu->advance(t_ns_, rig_.vehicle->state());
  rig_.autopilot->set_time(t_ns_);
}

void SimClock::end() {
  ended_ = true;
  if (executive_ != nullptr) {
    executive_->request_stop();
  }
}

void SimClock::settle_cycle() {
  cycle_pending_ = false;
  observer_.after_cycle(t_ns_);
  if (!observer_.after_step(t_ns_) || t_ns_ >= t_end_ns_) {
    end();
  }
}

void SimClock::sleep_until_ns(std::int64_t t_ns) {
  if (cycle_pending_) {
    settle_cycle();
  }
  while (!ended_ && t_ns_ < t_ns) {
    step();
    if (t_ns_ >= t_ns) {
      // The cycle is due: the packets since the last one must exist when it reads them.
      rig_.lidar->advance(lidar_track_);
      lidar_track_.erase(lidar_track_.begin(), lidar_track_.end() - 1);
      cycle_pending_ = true;
      return;
    }
    if (!observer_.after_step(t_ns_) || t_ns_ >= t_end_ns_) {
      end();
    }
  }
  t_ns_ = std::max(t_ns_, t_ns);  // ended: time jumps, the world stays where it stopped
}

void SimClock::finish() {
  if (cycle_pending_) {
    settle_cycle();
  }
}

}  // namespace saflip::sim
