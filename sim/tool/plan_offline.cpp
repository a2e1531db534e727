#include "plan_offline.hpp"

#include "saflip/core/horizon.hpp"
#include "saflip/core/nearest_source.hpp"
#include "saflip/core/spatial_index.hpp"
#include "saflip/core/surface_filter.hpp"

namespace saflip::tool {

OfflinePlan plan_offline(const sim::PointCloud& cloud, const core::ViewPose& pose, const core::PlannerParams& params,
                         const core::Signs& signs) {
  OfflinePlan plan;
  plan.points = cloud.points.size();
  if (cloud.points.empty() || cloud.points.size() > UINT32_MAX) {
    return plan;
  }
  const auto n = static_cast<std::uint32_t>(cloud.points.size());
  // PCD organised clouds are row-major (row = ring); saflip's scans are column-major.
  std::uint32_t rings = 1;
  std::uint32_t columns = n;
  std::vector<Eigen::Vector3f> points;
  if (cloud.height > 1 && static_cast<std::uint64_t>(cloud.width) * cloud.height == n) {
    rings = cloud.height;
    columns = cloud.width;
    points.resize(n);
    for (std::uint32_t r = 0; r < rings; ++r) {
      for (std::uint32_t c = 0; c < columns; ++c) {
        points[std::size_t{c} * rings + r] = cloud.points[std::size_t{r} * columns + c];
      }
    }
  } else {
    points = cloud.points;
  }
  core::ScanProcessor scan;
  core::OrganisedIndex index;
  if (!scan.init(n) || !index.init(n, rings) ||
      !scan.process(points, rings, columns, core::Transform::Identity(), pose, params.view, params.filter) ||
      !index.rebuild(scan.surface_map(), rings, scan.surface_columns())) {
    return plan;
  }
  plan.kept = scan.kept_points();
  const core::OrganisedSource surface(index, scan.surface_map());
  core::Horizon horizon;
  plan.status = core::plan_horizon(surface, pose, core::SignRule::fixed_signs(signs.h, signs.v), params.view, horizon);
  plan.steps.assign(horizon.steps.begin(), horizon.steps.begin() + horizon.size);
  return plan;
}

}  // namespace saflip::tool
