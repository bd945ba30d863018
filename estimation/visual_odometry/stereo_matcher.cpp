#include "estimation/visual_odometry/stereo_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deckloc::est::vo {
namespace {

// Sum of absolute differences of two mean-removed (2w+1)^2 patches: robust to the small gain
// difference of two sensors.
float patch_sad(const cv::Mat& a, int ax, int ay, const cv::Mat& b, int bx, int by, int w) {
  int sum_a = 0, sum_b = 0;
  for (int dy = -w; dy <= w; ++dy) {
    const std::uint8_t* ra = a.ptr<std::uint8_t>(ay + dy) + ax;
    const std::uint8_t* rb = b.ptr<std::uint8_t>(by + dy) + bx;
    for (int dx = -w; dx <= w; ++dx) { sum_a += ra[dx]; sum_b += rb[dx]; }
  }
  const float n = static_cast<float>((2 * w + 1) * (2 * w + 1));
  const float offset = static_cast<float>(sum_a - sum_b) / n;
  float sad = 0.0f;
  for (int dy = -w; dy <= w; ++dy) {
    const std::uint8_t* ra = a.ptr<std::uint8_t>(ay + dy) + ax;
    const std::uint8_t* rb = b.ptr<std::uint8_t>(by + dy) + bx;
    for (int dx = -w; dx <= w; ++dx)
      sad += std::abs(static_cast<float>(ra[dx]) - static_cast<float>(rb[dx]) - offset);
  }
  return sad;
}

}  // namespace

void StereoMatcher::match(const StereoIntrinsics& K, const OrbFeatures& right, StereoFrame& frame) {
  const std::size_t n = frame.left.keypoints.size();
  frame.u_right.assign(n, -1.0f);
  frame.depth.assign(n, -1.0f);
  frame.stereo_count = 0;
  const int height = frame.height;
  rows_.resize(static_cast<std::size_t>(height));
  for (auto& r : rows_) r.clear();
  // Each right feature is listed in the rows of its band (wider on coarser levels).
  for (std::size_t j = 0; j < right.keypoints.size(); ++j) {
    const cv::KeyPoint& k = right.keypoints[j];
    const double band = config_.row_band_px * right.level_scale[static_cast<std::size_t>(k.octave)];
    const int r0 = std::max(0, static_cast<int>(std::floor(k.pt.y - band)));
    const int r1 = std::min(height - 1, static_cast<int>(std::ceil(k.pt.y + band)));
    for (int r = r0; r <= r1; ++r) rows_[static_cast<std::size_t>(r)].push_back(static_cast<int>(j));
  }
  const double min_d = std::max(config_.min_disparity_px, K.fx * K.baseline_m / config_.max_depth_m);
  const double max_d = K.fx * K.baseline_m / config_.min_depth_m;
  const int w = config_.sad_half_window, L = config_.sad_search_px;
  costs_.clear();
  std::vector<float> sad(static_cast<std::size_t>(2 * L + 1));
  for (std::size_t i = 0; i < n; ++i) {
    const cv::KeyPoint& kl = frame.left.keypoints[i];
    const int row = std::clamp(cvRound(kl.pt.y), 0, height - 1);
    int best = std::numeric_limits<int>::max(), second = best, best_j = -1;
    for (const int j : rows_[static_cast<std::size_t>(row)]) {
      const cv::KeyPoint& kr = right.keypoints[static_cast<std::size_t>(j)];
      if (std::abs(kr.octave - kl.octave) > 1) continue;
      const double d = kl.pt.x - kr.pt.x;
      if (d < min_d - 1.0 || d > max_d) continue;  // 1 px slack for the sub-pixel step
      const int dist = descriptor_distance(frame.left.descriptors, static_cast<int>(i),
                                           right.descriptors, j);
      if (dist < best) { second = best; best = dist; best_j = j; }
      else if (dist < second) { second = dist; }
    }
    if (best_j < 0 || best > config_.max_hamming) continue;
    if (second != std::numeric_limits<int>::max() && best >= config_.ratio * second) continue;

    // Sub-pixel: SAD along the row on the left keypoint's level, parabola through the minimum.
    const std::size_t level = static_cast<std::size_t>(kl.octave);
    const double s = frame.left.level_scale[level];
    const cv::Mat& il = frame.left.pyramid[level];
    const cv::Mat& ir = right.pyramid[level];
    const int ul = cvRound(kl.pt.x / s), vl = cvRound(kl.pt.y / s);
    const int ur0 = cvRound(right.keypoints[static_cast<std::size_t>(best_j)].pt.x / s);
    if (vl - w < 0 || vl + w >= il.rows || ul - w < 0 || ul + w >= il.cols) continue;
    if (ur0 - L - w < 0 || ur0 + L + w >= ir.cols) continue;
    int best_k = 0;
    for (int k = -L; k <= L; ++k) {
      sad[static_cast<std::size_t>(k + L)] = patch_sad(il, ul, vl, ir, ur0 + k, vl, w);
      if (sad[static_cast<std::size_t>(k + L)] < sad[static_cast<std::size_t>(best_k + L)]) best_k = k;
    }
    if (best_k == -L || best_k == L) continue;  // the minimum is not bracketed
    const float c_m = sad[static_cast<std::size_t>(best_k + L - 1)];
    const float c_0 = sad[static_cast<std::size_t>(best_k + L)];
    const float c_p = sad[static_cast<std::size_t>(best_k + L + 1)];
    const float denom = 2.0f * (c_m + c_p - 2.0f * c_0);
    const float delta = denom > 0.0f ? (c_m - c_p) / denom : 0.0f;
    if (delta < -1.0f || delta > 1.0f) continue;
    const double u_right = (ur0 + best_k + delta) * s;
    const double d = kl.pt.x - u_right;
    if (d < min_d || d > max_d) continue;
    frame.u_right[i] = static_cast<float>(u_right);
    frame.depth[i] = static_cast<float>(K.depth_from_disparity(d));
    costs_.emplace_back(c_0, static_cast<int>(i));
  }
  // Matches whose patches agree much worse than the typical one are wrong (repeated texture).
  if (!costs_.empty()) {
    std::vector<std::pair<float, int>> sorted = costs_;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const float limit = static_cast<float>(config_.sad_outlier_factor) * sorted[sorted.size() / 2].first;
    for (const auto& [cost, i] : costs_) {
      if (cost > limit && limit > 0.0f) {
        frame.u_right[static_cast<std::size_t>(i)] = -1.0f;
        frame.depth[static_cast<std::size_t>(i)] = -1.0f;
      } else {
        ++frame.stereo_count;
      }
    }
  }
}

}  // namespace deckloc::est::vo
