#include "saflip/core/horizon.hpp"

#include <algorithm>

namespace saflip::core {

StepStatus plan_horizon(const NearestSource& surface, const ViewPose& start, const SignRule& rule,
                        const ViewParams& params, Horizon& out) {
  const std::uint32_t n = std::min(params.horizon, kMaxHorizon);
  out.size = 0;
  out.status = StepStatus::kOk;
  ViewPose from = start;
  const Eigen::Vector3d* prev_nu_y = nullptr;
  for (std::uint32_t k = 0; k < n; ++k) {
    ViewStep& step = out.steps[k];
    step = view_step(surface, from, prev_nu_y, rule, params);
    if (step.status != StepStatus::kOk) {
      out.status = step.status;
      return out.status;
    }
    ++out.size;
    from = step.ref;
    prev_nu_y = &step.frame.nu_y;
  }
  return out.status;
}

}  // namespace saflip::core
