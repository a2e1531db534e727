#pragma once
// The simulator's wiring (the HAL_SITL side of "one executive, two wirings", DESIGN 6): the world,
// the vehicle and its devices, the in-memory links, and the flight software reading them through
// the firmware's own decoders:
//
//   world (Embree) -> SimVelodyne -> byte-exact UDP payloads -> VelodyneSource -> LidarScan
//   vehicle        -> SimImu      -> DroneCAN frames        -> DroneCanImuSource -> ImuSample
//   vehicle estimate (noisy)      -> PoseSource;   FlightCycle reference -> the vehicle
//
// Host code: build_rig() allocates everything; nothing here runs a loop (SimClock steps the
// devices, the shared Executive runs the cycle).

#include <cstdint>
#include <memory>
#include <string>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/rt/cycle_task.hpp"
#include "saflip/rt/flight_cycle.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/run/sim_imu.hpp"
#include "saflip/sim/run/sim_lidar.hpp"
#include "saflip/sim/run/sim_mission.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

inline constexpr std::int64_t kSimT0Ns = 1'000'000'000;    // simulated time at take-off
inline constexpr std::int64_t kVehicleStepNs = 5'000'000;  // 200 Hz dynamics

/// The autopilot's side of the link, in process: its pose estimate out, the reference in. Always
/// in control (the simulator has no mode switches yet).
class InProcessAutopilot final : public hal::PoseSource, public hal::ReferenceSink {
 public:
  explicit InProcessAutopilot(Multirotor& v) : vehicle_(v) {}
  bool latest(hal::PoseEstimate& out) override;
  bool send(const hal::Reference& ref) override;
  void set_time(std::int64_t t_ns) { now_ns_ = t_ns; }

 private:
  Multirotor& vehicle_;
  std::int64_t now_ns_ = 0;
};

/// The flight software's cycle as the executive's task, until the firmware's FlightApp replaces it
/// here (a FlightApp is a CycleTask too: only SimRig::task changes).
class FlightCycleTask final : public rt::CycleTask {
 public:
  explicit FlightCycleTask(rt::FlightCycle& cycle) : cycle_(cycle) {}
  void run_cycle(std::int64_t now_ns) override { cycle_.step(now_ns); }

 private:
  rt::FlightCycle& cycle_;
};

struct SimRig {
  std::unique_ptr<World> world;
  // Devices and links.
  std::unique_ptr<MemoryDatagramLink> lidar_link;
  std::unique_ptr<MemoryCanBus> can_bus;
  std::unique_ptr<Multirotor> vehicle;
  std::unique_ptr<SimVelodyne> lidar;
  std::unique_ptr<SimImu> imu;
  std::unique_ptr<InProcessAutopilot> autopilot;
  // The flight software.
  std::unique_ptr<drivers::lidar_source::VelodyneSource> lidar_source;
  std::unique_ptr<drivers::can::dronecan::DroneCanImuSource> imu_source;
  std::unique_ptr<rt::TelemetryRing> telemetry;
  std::unique_ptr<rt::EventRing> events;
  std::unique_ptr<rt::FlightCycle> cycle;
  std::unique_ptr<rt::CycleTask> task;  // what the executive runs each period
};

/// Builds the world, devices and flight software for `m`. False with `error` naming the mission
/// file when the world cannot be built or the flight software refuses the configuration.
bool build_rig(const SimMission& m, SimRig& rig, std::string& error);

}  // namespace saflip::sim
