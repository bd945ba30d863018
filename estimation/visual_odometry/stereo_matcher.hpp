#pragma once
// Stereo correspondences along rows of a rectified pair (paper §3.1.1): each left ORB feature is
// compared by Hamming distance with the right features in a small band of rows around its own,
// at a disparity that keeps the depth in range; the best is accepted when it passes an absolute
// threshold and a ratio test against the second best, then refined to sub-pixel by a SAD patch
// search with a parabola through the three best costs; depth Z = fx b / d.
#include "estimation/visual_odometry/stereo_frame.hpp"

namespace deckloc::est::vo {

struct StereoMatcherConfig {
  int max_hamming = 75;           // of 256 bits (ORB-SLAM2's (TH_HIGH + TH_LOW) / 2)
  double ratio = 0.9;             // best < ratio * second best (different right feature)
  double row_band_px = 2.0;       // +- rows, times the keypoint's level scale
  int sad_half_window = 5;        // 11 x 11 SAD patch on the keypoint's level
  int sad_search_px = 3;          // +- columns searched around the descriptor match
  double min_disparity_px = 1.0;  // below this the depth is too uncertain to use
  double min_depth_m = 0.3;       // nearer is the airframe itself or a wrong match
  double max_depth_m = 120.0;     // farther is no better than a bearing
  // Reject refined matches whose SAD cost exceeds this multiple of the median (ORB-SLAM2: 1.5*1.4).
  double sad_outlier_factor = 2.1;
};

class StereoMatcher {
 public:
  explicit StereoMatcher(const StereoMatcherConfig& config = {}) : config_(config) {}
  // Fills frame.u_right, frame.depth and frame.stereo_count from frame.left and `right`.
  void match(const StereoIntrinsics& K, const OrbFeatures& right, StereoFrame& frame);
  const StereoMatcherConfig& config() const { return config_; }

 private:
  StereoMatcherConfig config_;
  std::vector<std::vector<int>> rows_;  // right keypoints per image row
  std::vector<std::pair<float, int>> costs_;  // (SAD cost, left index) of refined matches
};

}  // namespace deckloc::est::vo
