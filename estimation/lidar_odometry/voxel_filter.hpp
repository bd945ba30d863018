#pragma once
// Keeps one feature per cell of a voxel grid (the first in firing order), without allocating:
// the scratch buffer is reserved by the owner. Used to thin the candidates that scan-to-map
// matches, where the flat deck would otherwise outnumber everything else many times over.
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimation/lidar_odometry/feature_set.hpp"

namespace deckloc::est::lo {

// A key of the voxel holding p (21 bits per axis, +-1e6 voxels around the origin).
std::uint64_t voxel_key(const Eigen::Vector3d& p, double voxel_size_m);

class VoxelFilter {
 public:
  explicit VoxelFilter(std::size_t capacity) { scratch_.reserve(capacity); }
  // out = one feature of `in` per voxel of its deskewed position p.
  void apply(const std::vector<Feature>& in, double voxel_size_m, std::vector<Feature>& out);

 private:
  std::vector<std::pair<std::uint64_t, std::uint32_t>> scratch_;
};

}  // namespace deckloc::est::lo
