#pragma once
// nanoflann's point-cloud adaptor over a std::vector of points: the baseline a user of nanoflann
// would write, shared by the index and planner benchmarks.

#include <Eigen/Core>
#include <cstdint>
#include <nanoflann.hpp>
#include <vector>

namespace saflip::bench {

using Cloud = std::vector<Eigen::Vector3f>;

struct CloudAdaptor {
  const Cloud* pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*pts)[i][static_cast<int>(dim)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

}  // namespace saflip::bench
