#include "saflip/core/horizon.hpp"

#include <algorithm>

namespace saflip::core {

namespace {

// Each predicted step carries the directions and phase the one before it leaves (SignRule::after),
// as the mission does between cycles, so the horizon drawn is the path that will be flown.
StepStatus plan_steps(const NearestSource& surface, ViewPose from, const Eigen::Vector3d* prev_nu_y, SignRule rule,
                      const ViewParams& params, Horizon& out) {
  if (out.size > 0) {
    rule = rule.after(out.steps[out.size - 1].decision.signs);
    rule.turn_direction = out.steps[out.size - 1].turn_sign;
  }
  const std::uint32_t n = std::min(params.horizon, kMaxHorizon);
  for (std::uint32_t k = out.size; k < n; ++k) {
    ViewStep& step = out.steps[k];
    step = view_step(surface, from, prev_nu_y, rule, params);
    if (step.status != StepStatus::kOk) {
      out.status = step.status;
      return out.status;
    }
    ++out.size;
    rule = rule.after(step.decision.signs);
    rule.turn_direction = step.turn_sign;
    from = step.ref;
    prev_nu_y = &step.frame.nu_y;
  }
  return out.status;
}

}  // namespace

StepStatus plan_horizon(const NearestSource& surface, const ViewPose& start, const SignRule& rule,
                        const ViewParams& params, Horizon& out) {
  out.size = 0;
  out.status = StepStatus::kOk;
  return plan_steps(surface, start, nullptr, rule, params, out);
}

StepStatus extend_horizon(const NearestSource& surface, const SignRule& rule, const ViewParams& params, Horizon& out) {
  if (out.size == 0 || out.status != StepStatus::kOk) {
    return out.status;
  }
  const ViewStep& last = out.steps[out.size - 1];
  return plan_steps(surface, last.ref, &last.frame.nu_y, rule, params, out);
}

}  // namespace saflip::core
