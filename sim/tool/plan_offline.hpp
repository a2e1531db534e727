#pragma once
// Offline what-if planning for `saflip plan`: one scan-processing pass over a recorded cloud (in
// map) at a given pose, one index, one horizon - the same core code the firmware runs.
// Host only: allocates.

#include <cstdint>
#include <vector>

#include "saflip/core/planner_params.hpp"
#include "saflip/core/view_step.hpp"
#include "saflip/sim/point_cloud_io.hpp"

namespace saflip::tool {

struct OfflinePlan {
  core::StepStatus status = core::StepStatus::kNoSurface;
  std::vector<core::ViewStep> steps;  // the horizon (empty without a surface)
  std::uint64_t points = 0;           // in the cloud
  std::uint64_t kept = 0;             // by the surface filter
};

/// Organised PCD clouds (height > 1) are indexed as rings x columns; anything else as 1 x N.
OfflinePlan plan_offline(const sim::PointCloud& cloud, const core::ViewPose& pose, const core::PlannerParams& params,
                         const core::Signs& signs);

}  // namespace saflip::tool
