#include "estimation/lidar_odometry/voxel_filter.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::lo {
namespace {
constexpr int kBitsPerAxis = 21;
constexpr std::int64_t kVoxelOffset = std::int64_t{1} << (kBitsPerAxis - 1);
constexpr std::uint64_t kVoxelMask = (std::uint64_t{1} << kBitsPerAxis) - 1;
}  // namespace

std::uint64_t voxel_key(const Eigen::Vector3d& p, double size) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const auto c = static_cast<std::int64_t>(std::floor(p[a] / size)) + kVoxelOffset;
    key = (key << kBitsPerAxis) | (static_cast<std::uint64_t>(c) & kVoxelMask);
  }
  return key;
}

void VoxelFilter::apply(const std::vector<Feature>& in, double voxel_size_m, std::vector<Feature>& out) {
  scratch_.clear();
  for (std::uint32_t i = 0; i < in.size() && scratch_.size() < scratch_.capacity(); ++i) {
    scratch_.emplace_back(voxel_key(in[i].p, voxel_size_m), i);
  }
  std::sort(scratch_.begin(), scratch_.end());
  out.clear();
  for (std::size_t k = 0; k < scratch_.size(); ++k) {
    if (k > 0 && scratch_[k].first == scratch_[k - 1].first) continue;
    out.push_back(in[scratch_[k].second]);
  }
}

}  // namespace deckloc::est::lo
