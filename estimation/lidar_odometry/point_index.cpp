#include "estimation/lidar_odometry/point_index.hpp"

#include <nanoflann.hpp>

namespace deckloc::est::lo {

namespace {
constexpr std::size_t kLeafSize = 16;  // points per k-d tree leaf: a balance of build and query time
}

struct PointIndex::Tree {
  using Adaptor = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointIndex>,
                                                      PointIndex, 3, std::size_t>;
  explicit Tree(const PointIndex& cloud)
      : index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
  Adaptor index;
};

PointIndex::PointIndex(std::size_t capacity) { points_.reserve(capacity); }
PointIndex::~PointIndex() = default;

void PointIndex::rebuild() {
  if (!tree_) {
    tree_ = std::make_unique<Tree>(*this);  // builds over the current points
  } else {
    tree_->index.buildIndex();
  }
}

std::size_t PointIndex::knn(const Eigen::Vector3d& q, std::size_t k, std::size_t* indices,
                            double* squared_distances) const {
  if (!tree_ || points_.empty()) return 0;
  return tree_->index.knnSearch(q.data(), k, indices, squared_distances);
}

std::size_t PointIndex::knn_within(const Eigen::Vector3d& q, std::size_t k, double max_distance_m,
                                   std::size_t* indices, double* squared_distances) const {
  if (!tree_ || points_.empty() || k == 0) return 0;
  nanoflann::KNNResultSet<double, std::size_t, std::size_t> result(k);
  result.init(indices, squared_distances);
  squared_distances[k - 1] = max_distance_m * max_distance_m;  // the worst distance a neighbour may have
  tree_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.size();
}

}  // namespace deckloc::est::lo
