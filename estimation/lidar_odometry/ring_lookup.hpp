#pragma once
// The previous sweep's features arranged per ring and sorted by azimuth, so that "the nearest
// point on ring r" (the paper's l and m of §3.2.2) is a binary search and a short scan instead of a
// search over the whole cloud.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimation/lidar_odometry/feature_set.hpp"

namespace deckloc::est::lo {

class RingLookup {
 public:
  RingLookup(int max_rings, std::size_t capacity);

  void build(const std::vector<Feature>& features);
  // Index into the features given to build() of the point of `ring` nearest to q within
  // max_distance_m, other than `exclude`; -1 when there is none.
  long nearest_on_ring(const Eigen::Vector3d& q, int ring, double max_distance_m, long exclude = -1) const {
    return nearest_on_ring(q, azimuth_of(q), ring, max_distance_m, exclude);
  }
  // The same with q's azimuth_of(q) given: a source point is looked up on several rings, and the
  // arctangent was measured at a third of the lookups' cost.
  long nearest_on_ring(const Eigen::Vector3d& q, double azimuth, int ring, double max_distance_m,
                       long exclude = -1) const;
  static double azimuth_of(const Eigen::Vector3d& q);
  int rings() const { return static_cast<int>(by_ring_.size()); }

 private:
  struct Entry {
    double azimuth;
    std::uint32_t index;
  };
  std::vector<std::vector<Entry>> by_ring_;
  const std::vector<Feature>* features_ = nullptr;
};

}  // namespace deckloc::est::lo
