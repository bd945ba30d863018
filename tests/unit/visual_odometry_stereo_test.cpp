// Stereo visual odometry, front end: ORB spread over the image and stereo depth from disparity.
// The stereo pairs are synthetic: a random texture and the same texture shifted by a known
// (sub-pixel) disparity, i.e. a fronto-parallel plane at a known depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "estimation/visual_odometry/orb_extractor.hpp"
#include "estimation/visual_odometry/stereo_matcher.hpp"

namespace deckloc::est::vo {
namespace {

cv::Mat random_texture(int width, int height, std::uint64_t seed, double blur_sigma = 1.5) {
  cv::Mat noise(height, width, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat out;
  cv::GaussianBlur(noise, out, cv::Size(0, 0), blur_sigma);
  cv::normalize(out, out, 0, 255, cv::NORM_MINMAX);
  return out;
}

// The right image of a plane at disparity d: right(x, y) = left(x + d, y).
cv::Mat shifted(const cv::Mat& left, double d) {
  const cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, -d, 0, 1, 0);
  cv::Mat right;
  cv::warpAffine(left, right, A, left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return right;
}

StereoIntrinsics deck_camera() {  // the paper's 16 mm lens, 5.86 um pixels, 7 cm baseline
  StereoIntrinsics K;
  K.fx = K.fy = 16.0e3 / 5.86;
  K.cx = 480.0;
  K.cy = 270.0;
  K.baseline_m = 0.07;
  return K;
}

struct StereoRun {
  StereoFrame frame;
  OrbFeatures right;
};

void run_stereo(const cv::Mat& left, const cv::Mat& right, const StereoIntrinsics& K,
                const StereoMatcherConfig& config, StereoRun& run) {
  OrbExtractor extractor;
  run.frame.width = left.cols;
  run.frame.height = left.rows;
  extractor.extract(left, run.frame.left);
  extractor.extract(right, run.right);
  StereoMatcher(config).match(K, run.right, run.frame);
}

class VisualOdometryStereoDepth : public ::testing::TestWithParam<double> {};

TEST_P(VisualOdometryStereoDepth, DepthOfAPlaneWithinDisparityNoise) {
  const double d_true = GetParam();
  const StereoIntrinsics K = deck_camera();
  const double z_true = K.fx * K.baseline_m / d_true;
  const cv::Mat left = random_texture(960, 540, 11);
  StereoRun run;
  run_stereo(left, shifted(left, d_true), K, StereoMatcherConfig{}, run);
  ASSERT_GT(run.frame.stereo_count, 300) << "features " << run.frame.size();
  // Disparity noise of the sub-pixel step: 0.2 px bounds it for 95 % of the points.
  int within = 0, outliers = 0;
  double worst_depth_ratio = 0.0;
  for (std::size_t i = 0; i < run.frame.size(); ++i) {
    if (!run.frame.has_depth(i)) continue;
    const double d = run.frame.left.keypoints[i].pt.x - run.frame.u_right[i];
    if (std::abs(d - d_true) < 0.2) {
      ++within;
      const double z_bound = K.fx * K.baseline_m / (d_true - 0.2) - z_true;
      worst_depth_ratio = std::max(worst_depth_ratio, std::abs(run.frame.depth[i] - z_true) / z_bound);
    } else {
      ++outliers;
    }
  }
  EXPECT_GT(within, 0.95 * run.frame.stereo_count) << "outliers " << outliers;
  EXPECT_LE(worst_depth_ratio, 1.0);  // depth follows Z = fx b / d
}

INSTANTIATE_TEST_SUITE_P(VisualOdometryDisparities, VisualOdometryStereoDepth, ::testing::Values(2.3, 7.6, 19.25, 41.5));

TEST(VisualOdometryStereo, DepthLimitsRejectFarAndNearPoints) {
  const StereoIntrinsics K = deck_camera();
  const cv::Mat left = random_texture(960, 540, 12);
  const cv::Mat right = shifted(left, 4.0);  // Z = 47.8 m
  StereoMatcherConfig config;
  StereoRun run;
  run_stereo(left, right, K, config, run);
  const int all = run.frame.stereo_count;
  EXPECT_GT(all, 300);
  // The true match now lies outside the disparity window: nearly all features lose their depth,
  // and the few (wrong) matches left still respect the limit.
  auto depths_within = [&](double lo, double hi) {
    for (std::size_t i = 0; i < run.frame.size(); ++i)
      if (run.frame.has_depth(i) && (run.frame.depth[i] < lo || run.frame.depth[i] > hi)) return false;
    return true;
  };
  config.max_depth_m = 30.0;  // the plane is too far
  run_stereo(left, right, K, config, run);
  EXPECT_LT(run.frame.stereo_count, 0.1 * all);
  EXPECT_TRUE(depths_within(config.min_depth_m, 30.0));
  config.max_depth_m = 120.0;
  config.min_depth_m = 60.0;  // and here too near
  run_stereo(left, right, K, config, run);
  EXPECT_LT(run.frame.stereo_count, 0.1 * all);
  EXPECT_TRUE(depths_within(60.0, 120.0));
}

TEST(VisualOdometryOrb, FeaturesSpreadOverTheImageDespiteAStrongPatch) {
  // Left half faint texture, right half strong: an unbinned detector takes nearly all of its
  // budget from the right half; the grid keeps the faint half populated.
  cv::Mat image = random_texture(960, 540, 13);
  cv::Mat faint = image(cv::Rect(0, 0, 480, 540));
  faint.convertTo(faint, CV_8UC1, 0.2, 100);
  OrbExtractor extractor;
  OrbFeatures features;
  extractor.extract(image, features);
  ASSERT_EQ(features.descriptors.rows, static_cast<int>(features.keypoints.size()));
  ASSERT_GT(features.keypoints.size(), 1000u);
  const auto left_count = std::count_if(features.keypoints.begin(), features.keypoints.end(),
                                        [](const cv::KeyPoint& k) { return k.pt.x < 480; });
  EXPECT_GT(left_count, 0.3 * static_cast<double>(features.keypoints.size()));
  // Occupancy of a 12 x 6 grid over level 0.
  std::vector<int> cells(72, 0);
  for (const cv::KeyPoint& k : features.keypoints)
    ++cells[static_cast<std::size_t>(std::min(5, static_cast<int>(k.pt.y / 90)) * 12 +
                                     std::min(11, static_cast<int>(k.pt.x / 80)))];
  EXPECT_EQ(std::count(cells.begin(), cells.end(), 0), 0);

  // The same image through plain cv::ORB, for contrast: the faint half is starved.
  std::vector<cv::KeyPoint> plain;
  cv::ORB::create(1500)->detect(image, plain);
  const auto plain_left = std::count_if(plain.begin(), plain.end(), [](const cv::KeyPoint& k) { return k.pt.x < 480; });
  EXPECT_LT(plain_left, left_count);
}

}  // namespace
}  // namespace deckloc::est::vo
