#pragma once
// The prediction horizon (DESIGN 4.2): step 4.1 applied N times, each from the previous reference
// and its nu_y, all against the same scan (one index per scan - rebuilding it per step is the
// original code's bug). Fixed capacity kMaxHorizon; no allocation.

#include <array>
#include <cstdint>

#include "saflip/core/view_step.hpp"

namespace saflip::core {

struct Horizon {
  std::array<ViewStep, kMaxHorizon> steps{};
  std::uint32_t size = 0;
  /// kOk when all N steps succeeded; else the status of the first step that failed (the horizon
  /// holds the steps before it).
  StepStatus status = StepStatus::kNoSurface;

  [[nodiscard]] const ViewPose& reference(std::uint32_t k) const { return steps[k].ref; }
};

/// Plans min(params.horizon, kMaxHorizon) steps from `start` into `out`.
/// No allocation; O(N) nearest queries x 2. Pure; any thread.
StepStatus plan_horizon(const NearestSource& surface, const ViewPose& start, const SignRule& rule,
                        const ViewParams& params, Horizon& out);

/// Extends a horizon whose first `out.size` steps are already planned (e.g. a first step the
/// mission computed to judge its landmark) up to N steps, from the last reference. Same cost per
/// step as plan_horizon; a horizon that is empty or already failed is returned unchanged.
StepStatus extend_horizon(const NearestSource& surface, const SignRule& rule, const ViewParams& params, Horizon& out);

}  // namespace saflip::core
