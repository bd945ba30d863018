#include "estimation/lidar_odometry/scan_matcher.hpp"

#include <cmath>

namespace deckloc::est::lo {

ScanMatcher::ScanMatcher(const MatchConfig& config, int max_rings, std::size_t capacity)
    : config_(config),
      edge_index_(capacity),
      plane_index_(capacity),
      edge_rings_(max_rings, capacity),
      plane_rings_(max_rings, capacity) {}

void ScanMatcher::set_target(const FeatureSet& target) {
  target_ = &target;
  const auto position = [](const Feature& f) { return f.p; };
  edge_index_.build(target.edge_targets, position);
  plane_index_.build(target.plane_targets, position);
  edge_rings_.build(target.edge_targets);
  plane_rings_.build(target.plane_targets);
}

long ScanMatcher::nearest_on_neighbour_ring(const RingLookup& rings, const Eigen::Vector3d& q, double azimuth,
                                            int ring, double max_distance_m) const {
  long best = -1;
  double best_d2 = max_distance_m * max_distance_m;
  for (int step = 1; step <= config_.scan_ring_reach; ++step) {
    for (const int r : {ring - step, ring + step}) {
      const long idx = rings.nearest_on_ring(q, azimuth, r, max_distance_m);
      if (idx < 0) continue;
      const auto& targets = &rings == &edge_rings_ ? target_->edge_targets : target_->plane_targets;
      const double d2 = (targets[static_cast<std::size_t>(idx)].p - q).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = idx;
      }
    }
  }
  return best;
}

void ScanMatcher::match(const Eigen::Isometry3d& T, const FeatureSet& source, Correspondences& out) const {
  out.clear();
  if (!target_) return;
  std::size_t j = 0;
  double d2 = 0;
  for (const Feature& f : source.edges) {
    const Eigen::Vector3d q = T * f.p;
    if (edge_index_.knn_within(q, 1, config_.scan_max_distance_m, &j, &d2) == 0) continue;
    const Feature& fj = target_->edge_targets[j];
    const long l = nearest_on_neighbour_ring(edge_rings_, q, RingLookup::azimuth_of(q), fj.ring, config_.scan_max_distance_m);
    if (l < 0) continue;
    const Eigen::Vector3d& xl = target_->edge_targets[static_cast<std::size_t>(l)].p;
    if ((fj.p - xl).norm() < 1e-3) continue;
    out.lines.push_back({f.p, fj.p, xl});
  }
  for (const Feature& f : source.planes) {
    const Eigen::Vector3d q = T * f.p;
    if (plane_index_.knn_within(q, 1, config_.scan_max_distance_m, &j, &d2) == 0) continue;
    const Feature& fj = target_->plane_targets[j];
    const double azimuth = RingLookup::azimuth_of(q);
    const long l = plane_rings_.nearest_on_ring(q, azimuth, fj.ring, config_.scan_max_distance_m, static_cast<long>(j));
    const long m = nearest_on_neighbour_ring(plane_rings_, q, azimuth, fj.ring, config_.scan_adjacent_ring_distance_m);
    if (l < 0 || m < 0) continue;
    const Eigen::Vector3d u = fj.p - target_->plane_targets[static_cast<std::size_t>(l)].p;
    const Eigen::Vector3d v = fj.p - target_->plane_targets[static_cast<std::size_t>(m)].p;
    const Eigen::Vector3d n = u.cross(v);  // eq. 15: (X_j - X_l) x (X_j - X_m)
    if (n.norm() < config_.min_triangle_sine * u.norm() * v.norm()) continue;
    const Eigen::Vector3d normal = n.normalized();
    // j, l, m may straddle two surfaces (a box standing on the floor): the next point along each
    // of the two rings, beyond l and beyond m, must lie on the plane too.
    const auto on_plane = [&](long a, long b) {
      const Feature& fa = target_->plane_targets[static_cast<std::size_t>(a)];
      const Eigen::Vector3d beyond = fa.p + (fa.p - target_->plane_targets[static_cast<std::size_t>(b)].p);
      const long c = plane_rings_.nearest_on_ring(beyond, fa.ring, config_.scan_max_distance_m, a);
      return c >= 0 && c != b &&
             std::abs(normal.dot(target_->plane_targets[static_cast<std::size_t>(c)].p - fj.p)) <= config_.plane_max_deviation_m;
    };
    if (!on_plane(static_cast<long>(j), l) || !on_plane(m, static_cast<long>(j))) continue;
    out.planes.push_back({f.p, fj.p, normal});
  }
}

}  // namespace deckloc::est::lo
