#pragma once
// One processed stereo frame: the left image's ORB features, for each the matched right-image
// column and the depth from disparity (or none), and a grid over the keypoints for the
// projection-guided search of the tracker.
#include <cstdint>
#include <vector>

#include "estimation/visual_odometry/orb_extractor.hpp"
#include "estimation/visual_odometry/stereo_camera.hpp"

namespace deckloc::est::vo {

inline constexpr std::int32_t kNoMapPoint = -1;

struct StereoFrame {
  OrbFeatures left;
  std::vector<float> u_right;  // sub-pixel right column, < 0 when the feature has no stereo match
  std::vector<float> depth;    // metres, <= 0 when none
  int width = 0, height = 0;
  int stereo_count = 0;        // features with a valid depth

  // Keypoint grid (level-0 pixels) for searches in a window.
  int grid_cell_px = 32;
  int grid_cols = 0, grid_rows = 0;
  std::vector<std::vector<int>> grid;

  std::size_t size() const { return left.keypoints.size(); }
  bool has_depth(std::size_t i) const { return depth[i] > 0.0f; }

  void build_grid(int cell_px);
  // Indices of keypoints within `radius` px of (u, v) with octave in [min_octave, max_octave].
  void features_in_area(float u, float v, float radius, int min_octave, int max_octave,
                        std::vector<int>& out) const;
};

}  // namespace deckloc::est::vo
