#pragma once
// The bounded local map of §3.2 ("scan-map"): a ring of the most recent keyframes' features in the
// map frame. Its capacity (keyframes x points per keyframe) is fixed at construction and every
// buffer is reserved then; a new keyframe overwrites the oldest, so the map never grows with the
// length of a run. Each keyframe is downsampled on a voxel grid before it is stored.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/feature_set.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/point_index.hpp"

namespace deckloc::est::lo {

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& config);

  // Whether the lidar at T_map_lidar is far enough from the last keyframe to add one.
  bool wants_keyframe(const Eigen::Isometry3d& T_map_lidar) const;
  // Adds the sweep's targets (deskewed) at T_map_lidar as the newest keyframe and rebuilds the
  // search trees.
  void insert(const FeatureSet& features, const Eigen::Isometry3d& T_map_lidar);

  // Forgets every keyframe (the buffers keep their capacity).
  void clear();

  bool empty() const { return stored_ == 0; }
  std::size_t keyframes() const { return stored_; }
  std::size_t edge_points() const { return edge_index_.size(); }
  std::size_t plane_points() const { return plane_index_.size(); }
  std::size_t paint_points() const { return paint_index_.size(); }
  std::size_t point_capacity() const {
    return edge_index_.capacity() + plane_index_.capacity() + paint_index_.capacity();
  }
  const PointIndex& edges() const { return edge_index_; }
  const PointIndex& planes() const { return plane_index_; }
  const PointIndex& paints() const { return paint_index_; }

 private:
  struct Keyframe {
    std::vector<Eigen::Vector3d> edges, planes, paints;
  };
  void rebuild(std::vector<Eigen::Vector3d> Keyframe::*member, PointIndex& index);
  void downsample_into(const std::vector<Feature>& in, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3d>& out);

  LocalMapConfig config_;
  std::vector<Keyframe> ring_;
  std::size_t next_ = 0, stored_ = 0;
  Eigen::Isometry3d last_keyframe_ = Eigen::Isometry3d::Identity();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> voxel_scratch_;
  std::vector<Eigen::Vector3d> all_scratch_;
  PointIndex edge_index_, plane_index_, paint_index_;
};

}  // namespace deckloc::est::lo
