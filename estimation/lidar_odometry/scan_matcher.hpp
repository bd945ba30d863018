#pragma once
// Scan-to-scan association as in §3.2.2 against the previous sweep's feature targets:
//   edge i:   j = nearest edge target, l = nearest edge target on a neighbouring ring of j;
//   planar i: j = nearest planar target, l = nearest on the same ring as j, m = nearest on a
//             neighbouring ring; the plane through j, l, m.
#include "estimation/lidar_odometry/correspondences.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/point_index.hpp"
#include "estimation/lidar_odometry/ring_lookup.hpp"

namespace deckloc::est::lo {

class ScanMatcher : public Matcher {
 public:
  ScanMatcher(const MatchConfig& config, int max_rings, std::size_t capacity);

  // The target features (deskewed, in their sweep-start frame) must outlive the matcher's use.
  void set_target(const FeatureSet& target);
  bool has_target() const { return target_ != nullptr; }
  void match(const Eigen::Isometry3d& T_target_source, const FeatureSet& source,
             Correspondences& out) const override;

 private:
  long nearest_on_neighbour_ring(const RingLookup& rings, const Eigen::Vector3d& q, double azimuth, int ring,
                                 double max_distance_m) const;

  MatchConfig config_;
  PointIndex edge_index_, plane_index_;
  RingLookup edge_rings_, plane_rings_;
  const FeatureSet* target_ = nullptr;
};

}  // namespace deckloc::est::lo
