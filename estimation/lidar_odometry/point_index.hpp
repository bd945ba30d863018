#pragma once
// A k-d tree (nanoflann) over a cloud of 3-D points, rebuilt whenever the cloud changes. The cloud
// storage is reserved once; nanoflann's own node pool is the only allocation of a rebuild.
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace deckloc::est::lo {

class PointIndex {
 public:
  explicit PointIndex(std::size_t capacity);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Copies at most capacity() points and builds the tree over them.
  template <typename Range, typename PositionOf>
  void build(const Range& items, PositionOf&& position_of) {
    points_.clear();
    for (const auto& item : items) {
      if (points_.size() == points_.capacity()) break;
      points_.push_back(position_of(item));
    }
    rebuild();
  }
  // Up to k nearest neighbours of q, nearest first; returns how many were found.
  std::size_t knn(const Eigen::Vector3d& q, std::size_t k, std::size_t* indices, double* squared_distances) const;
  // The same, counting only neighbours closer than max_distance_m: the bound prunes the tree
  // search from the start (measured: the map's k-d tree queries were a quarter of a sweep's time),
  // and whenever all k lie within it they are exactly those knn() returns.
  std::size_t knn_within(const Eigen::Vector3d& q, std::size_t k, double max_distance_m, std::size_t* indices,
                         double* squared_distances) const;
  const Eigen::Vector3d& point(std::size_t i) const { return points_[i]; }
  std::size_t size() const { return points_.size(); }
  std::size_t capacity() const { return points_.capacity(); }

  // nanoflann's dataset interface.
  std::size_t kdtree_get_point_count() const { return points_.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points_[i][static_cast<Eigen::Index>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }

 private:
  void rebuild();
  struct Tree;
  std::vector<Eigen::Vector3d> points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace deckloc::est::lo
