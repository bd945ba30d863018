#include "estimation/lidar_odometry/map_matcher.hpp"

#include <array>

#include <Eigen/Eigenvalues>

namespace deckloc::est::lo {
namespace {

constexpr std::size_t kMaxNeighbours = 16;
constexpr double kLineHalfLengthM = 0.1;  // X_j, X_l placed this far either side of the centroid

// The scatter of the k nearest points of q; false when fewer than k lie within reach.
bool neighbourhood(const PointIndex& index, const Eigen::Vector3d& q, std::size_t k, double max_distance_m,
                   Eigen::Vector3d& centroid, Eigen::Matrix3d& scatter, std::array<std::size_t, kMaxNeighbours>& ids) {
  std::array<double, kMaxNeighbours> d2{};
  if (index.knn_within(q, k, max_distance_m, ids.data(), d2.data()) < k) return false;
  centroid.setZero();
  for (std::size_t i = 0; i < k; ++i) centroid += index.point(ids[i]);
  centroid /= static_cast<double>(k);
  scatter.setZero();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d d = index.point(ids[i]) - centroid;
    scatter += d * d.transpose();
  }
  scatter /= static_cast<double>(k);
  return true;
}

}  // namespace

void MapMatcher::match(const Eigen::Isometry3d& T, const FeatureSet& source, Correspondences& out) const {
  out.clear();
  const std::size_t k = std::min<std::size_t>(kMaxNeighbours, static_cast<std::size_t>(config_.neighbours));
  std::array<std::size_t, kMaxNeighbours> ids{};
  Eigen::Vector3d c;
  Eigen::Matrix3d S;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  for (const Feature& f : source.edges) {
    if (!neighbourhood(map_.edges(), T * f.p, k, config_.max_neighbour_distance_m, c, S, ids)) continue;
    eig.computeDirect(S);  // eigenvalues ascending
    const Eigen::Vector3d lambda = eig.eigenvalues();
    if (lambda(2) < config_.line_eigen_ratio * lambda(1)) continue;  // not a line
    const Eigen::Vector3d u = eig.eigenvectors().col(2);
    out.lines.push_back({f.p, c + kLineHalfLengthM * u, c - kLineHalfLengthM * u});
  }
  // Paint points against the painted lines of the map: eq. 14 again, down-weighted (a paint point
  // lies anywhere across its stripe). Where paint is not a line (a filled mark, a digit's corner)
  // the eigenvalue test refuses it.
  const std::size_t k_paint = std::min<std::size_t>(kMaxNeighbours, static_cast<std::size_t>(config_.paint_neighbours));
  for (const Feature& f : source.paint_targets) {
    if (!neighbourhood(map_.paints(), T * f.p, k_paint, config_.paint_max_neighbour_distance_m, c, S, ids)) continue;
    eig.computeDirect(S);
    const Eigen::Vector3d lambda = eig.eigenvalues();
    if (lambda(2) < config_.line_eigen_ratio * lambda(1)) continue;
    const Eigen::Vector3d u = eig.eigenvectors().col(2);
    out.lines.push_back({f.p, c + kLineHalfLengthM * u, c - kLineHalfLengthM * u, config_.paint_weight});
  }
  for (const Feature& f : source.planes) {
    if (!neighbourhood(map_.planes(), T * f.p, k, config_.max_neighbour_distance_m, c, S, ids)) continue;
    eig.computeDirect(S);
    if (eig.eigenvalues()(1) < config_.plane_min_spread_m2) continue;  // collinear: no plane
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    bool flat = true;
    for (std::size_t i = 0; i < k && flat; ++i) flat = std::abs(n.dot(map_.planes().point(ids[i]) - c)) <= config_.plane_max_deviation_m;
    if (flat) out.planes.push_back({f.p, c, n});
  }
}

}  // namespace deckloc::est::lo
