#pragma once
// Projection-guided matching (paper §3.1.2 "constant-velocity model", ORB-SLAM2's
// SearchByProjection): each local-map point is projected with a pose guess into the left image
// and compared only with the keypoints in a window around it, at the pyramid level predicted
// from its distance, and (for stereo keypoints) whose right column agrees with the predicted one.
// A keypoint claimed by several points keeps the one with the smallest Hamming distance.
#include <vector>

#include <Eigen/Geometry>

#include "estimation/visual_odometry/local_map.hpp"
#include "estimation/visual_odometry/stereo_frame.hpp"
#include "estimation/visual_odometry/visual_odometry_config.hpp"

namespace deckloc::est::vo {

struct FrameMatches {
  std::vector<int> point;             // per keypoint: map point slot or kNoMapPoint
  std::vector<std::uint32_t> generation;
  std::vector<int> distance;          // Hamming distance of that match

  void reset(std::size_t n) {
    point.assign(n, kNoMapPoint);
    generation.assign(n, 0);
    distance.assign(n, 256);
  }
  int count() const;
};

// Searches the points in `candidates` (map slots) not yet matched in `matches`; returns the
// number of new matches. `radius_px` is scaled by the predicted level's scale.
int search_by_projection(LocalMap& map, const std::vector<int>& candidates, const StereoFrame& frame,
                         const StereoIntrinsics& K, const Eigen::Isometry3d& T_w_c, double radius_px,
                         const ProjectionSearchConfig& config, int frame_index, bool count_visible,
                         FrameMatches& matches);

}  // namespace deckloc::est::vo
