#pragma once
// A feature of the current sweep paired with the line or plane it should lie on in the target
// (the previous sweep, or the local map), and the interface both matchers share.
#include <vector>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/feature_set.hpp"

namespace deckloc::est::lo {

// Eq. 14: the source point should lie on the line through X_j and X_l of the target.
struct LineCorrespondence {
  Eigen::Vector3d src;   // current sweep, sweep-start frame
  Eigen::Vector3d a, b;  // X_j, X_l in the target frame
  double weight = 1.0;   // relative to MatchConfig::edge_weight (paint lines weigh less)
};

// Eq. 15: the source point should lie on the plane through X_j with unit normal
// n = (X_j - X_l) x (X_j - X_m) / |(X_j - X_l) x (X_j - X_m)| (or a least-squares plane).
struct PlaneCorrespondence {
  Eigen::Vector3d src;
  Eigen::Vector3d point;   // X_j
  Eigen::Vector3d normal;  // unit
};

struct Correspondences {
  std::vector<LineCorrespondence> lines;
  std::vector<PlaneCorrespondence> planes;
  void clear() {
    lines.clear();
    planes.clear();
  }
  std::size_t size() const { return lines.size() + planes.size(); }
};

// Associates the source features, moved by the current estimate T_target_source, with the target.
class Matcher {
 public:
  virtual ~Matcher() = default;
  virtual void match(const Eigen::Isometry3d& T_target_source, const FeatureSet& source,
                     Correspondences& out) const = 0;
};

}  // namespace deckloc::est::lo
