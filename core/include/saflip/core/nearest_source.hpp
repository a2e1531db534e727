#pragma once
// What the planner and safety ask of a point set: the nearest point, and whether any point lies
// within a radius. An interface so that the planner's equations run unchanged on saflip's
// organised index and on the nanoflann baseline the benchmark compares it with (DESIGN 9).
//
// Implementations must be exact. Calls: no allocation; const, so concurrent queries are fine;
// never concurrent with a rebuild of the data behind them.

#include <Eigen/Core>
#include <span>

#include "saflip/core/spatial_index.hpp"

namespace saflip::core {

class NearestSource {
 public:
  /// Nearest point to q; false (p_out untouched) when the set is empty.
  virtual bool nearest(const Eigen::Vector3f& q, Eigen::Vector3f& p_out) const = 0;
  /// True when some point lies within radius_m of q.
  [[nodiscard]] virtual bool any_within(const Eigen::Vector3f& q, float radius_m) const = 0;

  NearestSource() = default;
  NearestSource(const NearestSource&) = default;
  NearestSource& operator=(const NearestSource&) = default;
  virtual ~NearestSource() = default;
};

/// An OrganisedIndex together with the points it was built on. Cost: the index's.
class OrganisedSource final : public NearestSource {
 public:
  OrganisedSource(const OrganisedIndex& index, std::span<const Eigen::Vector3f> points)
      : index_(&index), points_(points) {}
  bool nearest(const Eigen::Vector3f& q, Eigen::Vector3f& p_out) const override {
    Neighbour n;
    if (!index_->nearest(q, n) || n.index >= points_.size()) {
      return false;
    }
    p_out = points_[n.index];
    return true;
  }
  [[nodiscard]] bool any_within(const Eigen::Vector3f& q, float radius_m) const override {
    return index_->any_within(q, radius_m);
  }

 private:
  const OrganisedIndex* index_;
  std::span<const Eigen::Vector3f> points_;
};

}  // namespace saflip::core
