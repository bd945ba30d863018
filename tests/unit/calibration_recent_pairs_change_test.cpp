// The recent-pairs change test (estimation/calibration/recent_pairs_change_test.hpp): on planar
// taxiing with the odometries' configured noise, newest pairs from the same mount stay inside the
// gate, and newest pairs seen through a mount knocked by 2 degrees and 5 cm fall outside it.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "calibration_hand_eye_motions.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/recent_pairs_change_test.hpp"

namespace deckloc {
namespace {

using est::calib::HandEyeConfig;
using est::calib::MotionPair;
using est::calib::RecentPairsChangeConfig;

constexpr int kWindowPairs = 60;

HandEyeConfig whitened_as_generated(const test::MotionNoise& noise) {
  HandEyeConfig c;
  // A and B each carry the noise: their residual has about sqrt(2) times it per axis.
  c.rotation_sigma_rad = 1.41 * noise.rotation_sigma_rad;
  c.translation_sigma_m = 1.41 * noise.translation_sigma_m;
  return c;
}

// A window of kWindowPairs: the first from X, the newest n from `X_recent` (planar taxiing, as on the deck).
std::vector<MotionPair> window_with_recent(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_recent, std::size_t n,
                                           unsigned seed, const test::MotionNoise& noise) {
  test::MotionSpec spec;
  spec.planar = true;
  spec.pairs = kWindowPairs - static_cast<int>(n);
  spec.seed = seed;
  std::vector<MotionPair> pairs = test::synthetic_motion_pairs(X, spec, noise);
  spec.pairs = static_cast<int>(n);
  spec.seed = seed + 1000;
  for (const MotionPair& p : test::synthetic_motion_pairs(X_recent, spec, noise)) pairs.push_back(p);
  return pairs;
}

TEST(RecentPairsChange, SameMountStaysInsideTheGateAKnockLeavesIt) {
  const test::MotionNoise noise;
  const HandEyeConfig he = whitened_as_generated(noise);
  const RecentPairsChangeConfig cfg;
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  const Eigen::Isometry3d knocked = est::calib::perturbed_extrinsic(
      X, (est::calib::Vector6() << 0.03, -0.03, 0.028, 0.021, -0.017, 0.021).finished());  // 5 cm, ~2 degrees
  std::vector<MotionPair> scratch;
  int same_outside = 0, knocked_inside = 0;
  double same_max = 0.0, knocked_min = 1e9;
  constexpr unsigned kSeeds = 20;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    for (const bool knock : {false, true}) {
      const std::vector<MotionPair> pairs = window_with_recent(X, knock ? knocked : X, cfg.pairs, seed, noise);
      const est::calib::HandEyeResult window_fit = est::calib::calibrate_hand_eye(pairs, X, he);
      ASSERT_TRUE(window_fit.ok()) << window_fit.message;
      const est::calib::RecentPairsChangeResult r = est::calib::test_recent_pairs(pairs, window_fit, he, cfg, scratch);
      ASSERT_TRUE(r.tested);
      if (knock) {
        knocked_inside += !r.out_of_gate;
        knocked_min = std::min(knocked_min, r.statistic);
      } else {
        same_outside += r.out_of_gate;
        same_max = std::max(same_max, r.statistic);
      }
    }
  }
  std::printf("statistic over %u windows: same mount max %.1f, knocked min %.1f (gate %.2f)\n", kSeeds, same_max,
              knocked_min, cfg.gate_chi2);
  EXPECT_EQ(same_outside, 0);
  EXPECT_EQ(knocked_inside, 0);
}

TEST(RecentPairsChange, NotTestedWithoutTwiceTheRecentPairsOrWhenOff) {
  const test::MotionNoise noise;
  const HandEyeConfig he = whitened_as_generated(noise);
  RecentPairsChangeConfig cfg;
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  test::MotionSpec spec;
  spec.planar = true;
  spec.pairs = static_cast<int>(2 * cfg.pairs) - 1;
  const std::vector<MotionPair> pairs = test::synthetic_motion_pairs(X, spec, noise);
  const est::calib::HandEyeResult fit = est::calib::calibrate_hand_eye(pairs, X, he);
  std::vector<MotionPair> scratch;
  EXPECT_FALSE(est::calib::test_recent_pairs(pairs, fit, he, cfg, scratch).tested);
  spec.pairs = kWindowPairs;
  const std::vector<MotionPair> full = test::synthetic_motion_pairs(X, spec, noise);
  const est::calib::HandEyeResult full_fit = est::calib::calibrate_hand_eye(full, X, he);
  EXPECT_TRUE(est::calib::test_recent_pairs(full, full_fit, he, cfg, scratch).tested);
  cfg.pairs = 0;
  EXPECT_FALSE(est::calib::test_recent_pairs(full, full_fit, he, cfg, scratch).tested);
}

}  // namespace
}  // namespace deckloc
