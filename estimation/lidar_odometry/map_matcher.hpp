#pragma once
// Scan-to-map association against the local map: the k nearest map points of a moved source
// feature are fitted with a line (edges, eq. 14 through two points of the fit) or a plane (planar
// points, eq. 15 with the least-squares plane), and accepted only when the fit is clean.
#include "estimation/lidar_odometry/correspondences.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/local_map.hpp"

namespace deckloc::est::lo {

class MapMatcher : public Matcher {
 public:
  MapMatcher(const MatchConfig& config, const LocalMap& map) : config_(config), map_(map) {}
  void match(const Eigen::Isometry3d& T_map_source, const FeatureSet& source, Correspondences& out) const override;

 private:
  MatchConfig config_;
  const LocalMap& map_;
};

}  // namespace deckloc::est::lo
