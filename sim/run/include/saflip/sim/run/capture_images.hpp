#pragma once
// `saflip sim run --images`: the camera's image at every capture and the capture set a
// photogrammetry tool reads (sim/render/capture_set.hpp), from the mission's camera.
//
// Host code: allocates; renders on a worker pool of its own; one caller thread.

#include <cstdint>
#include <span>
#include <string>

#include "saflip/sim/run/sim_mission.hpp"
#include "saflip/sim/scoring/captures.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

/// Renders every capture of a flown mission. `true_path_m` holds the vehicle's true position every
/// `step_ns` from `t0_ns` (for the velocity that blurs an image when sim.exposure_s > 0).
bool write_capture_images(const SimMission& mission, const World& world, std::span<const Capture> captures,
                          std::span<const Eigen::Vector3d> true_path_m, std::int64_t t0_ns, std::int64_t step_ns,
                          std::span<const SurfaceSample> roi, const std::string& out_dir, std::string& error);

}  // namespace saflip::sim
