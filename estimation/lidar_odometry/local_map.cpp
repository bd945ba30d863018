#include "estimation/lidar_odometry/local_map.hpp"

#include "estimation/lidar_odometry/voxel_filter.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est::lo {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace

LocalMap::LocalMap(const LocalMapConfig& config)
    : config_(config),
      ring_(config.keyframes),
      edge_index_(config.keyframes * config.max_points_per_keyframe),
      plane_index_(config.keyframes * config.max_points_per_keyframe),
      paint_index_(config.keyframes * config.max_points_per_keyframe) {
  for (Keyframe& k : ring_) {
    k.edges.reserve(config.max_points_per_keyframe);
    k.planes.reserve(config.max_points_per_keyframe);
    k.paints.reserve(config.max_points_per_keyframe);
  }
  voxel_scratch_.reserve(config.max_points_per_keyframe * 4);
  all_scratch_.reserve(config.keyframes * config.max_points_per_keyframe);
}

bool LocalMap::wants_keyframe(const Eigen::Isometry3d& T) const {
  if (stored_ == 0) return true;
  const Eigen::Isometry3d d = last_keyframe_.inverse() * T;
  const double angle = Eigen::AngleAxisd(d.linear()).angle();
  return d.translation().norm() >= config_.keyframe_distance_m || angle >= config_.keyframe_angle_deg * kDegToRad;
}

void LocalMap::downsample_into(const std::vector<Feature>& in, const Eigen::Isometry3d& T,
                               std::vector<Eigen::Vector3d>& out) {
  // One point per voxel (the first seen); sorting by key keeps it allocation-free.
  voxel_scratch_.clear();
  for (std::uint32_t i = 0; i < in.size() && voxel_scratch_.size() < voxel_scratch_.capacity(); ++i) {
    voxel_scratch_.emplace_back(voxel_key(T * in[i].p, config_.voxel_size_m), i);
  }
  std::sort(voxel_scratch_.begin(), voxel_scratch_.end());
  out.clear();
  for (std::size_t k = 0; k < voxel_scratch_.size() && out.size() < out.capacity(); ++k) {
    if (k > 0 && voxel_scratch_[k].first == voxel_scratch_[k - 1].first) continue;
    out.push_back(T * in[voxel_scratch_[k].second].p);
  }
}

void LocalMap::insert(const FeatureSet& features, const Eigen::Isometry3d& T) {
  Keyframe& k = ring_[next_];
  downsample_into(features.edge_targets, T, k.edges);
  downsample_into(features.plane_targets, T, k.planes);
  downsample_into(features.paint_targets, T, k.paints);
  next_ = (next_ + 1) % ring_.size();
  stored_ = std::min(stored_ + 1, ring_.size());
  last_keyframe_ = T;
  rebuild(&Keyframe::edges, edge_index_);
  rebuild(&Keyframe::planes, plane_index_);
  rebuild(&Keyframe::paints, paint_index_);
}

void LocalMap::clear() {
  for (Keyframe& k : ring_) {
    k.edges.clear();
    k.planes.clear();
    k.paints.clear();
  }
  next_ = stored_ = 0;
  last_keyframe_ = Eigen::Isometry3d::Identity();
  rebuild(&Keyframe::edges, edge_index_);
  rebuild(&Keyframe::planes, plane_index_);
  rebuild(&Keyframe::paints, paint_index_);
}

void LocalMap::rebuild(std::vector<Eigen::Vector3d> Keyframe::*member, PointIndex& index) {
  const auto identity = [](const Eigen::Vector3d& p) { return p; };
  all_scratch_.clear();
  for (std::size_t i = 0; i < stored_; ++i) {
    const std::vector<Eigen::Vector3d>& points = ring_[i].*member;
    all_scratch_.insert(all_scratch_.end(), points.begin(), points.end());
  }
  index.build(all_scratch_, identity);
}

}  // namespace deckloc::est::lo
