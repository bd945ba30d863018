// The gyro's rotation between nodes as a factor of the fusion (FusionConfig::gyro_factor): it holds
// the heading while the lidar carries the pose alone, and says nothing where its samples do not
// cover an interval.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

// Heading of the fused body against the truth (rotation about the body's z axis), radians.
double heading_error(const fu::FusedPose& p) {
  const Eigen::AngleAxisd e(truth_at(p.stamp_s).linear().transpose() * p.T_deck_body.linear());
  return std::abs(e.angle() * e.axis().z());
}

// The test streams over 40 s with no camera frames in 10-30 s (the lidar alone), whose rotation
// walks by 2 mrad per interval (as it reports), and the gyro of the truth plus `gyro_bias`.
struct LidarAloneRun {
  double worst_heading_rad = 0;  // over the camera's gap
  fu::FusionCounters counters;
};

LidarAloneRun run_lidar_alone(bool gyro_factor, const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero(),
                              double gyro_rate_hz = 100.0) {
  StreamOptions o;
  o.duration_s = 40.0;
  o.lidar.sigma_rotation_rad = 0.002;
  std::vector<StreamEvent> events = make_streams(o);
  events.erase(std::remove_if(events.begin(), events.end(),
                              [](const StreamEvent& e) {
                                return e.m.kind == fu::MeasurementKind::kVisualFrame && e.m.to_s > 10.0 && e.m.from_s < 30.0;
                              }),
               events.end());
  fu::FusionConfig config = stream_fusion_config();
  config.gyro_factor.enabled = gyro_factor;
  fu::FusionEstimator f = make_estimator(config);
  LidarAloneRun r;
  for (const fu::FusedPose& p : run_fusion_with_gyro(f, events, gyro_of_truth(o.duration_s, gyro_rate_hz, gyro_bias))) {
    if (p.stamp_s > 10.0 && p.stamp_s < 30.0) r.worst_heading_rad = std::max(r.worst_heading_rad, heading_error(p));
  }
  r.counters = f.counters();
  return r;
}

TEST(FusionGyroFactor, HoldsTheHeadingWhileTheLidarCarriesAlone) {
  const LidarAloneRun without = run_lidar_alone(false), with = run_lidar_alone(true);
  // Without it the heading walks with the lidar's 2 mrad per interval: ~28 mrad in 20 s at
  // 1 sigma. With it, against the factor's 0.35 mrad per interval (0.2 degrees/s): ~5 mrad.
  // Measured: 48 mrad worst without, 2.7 with.
  EXPECT_GT(without.worst_heading_rad, 0.01);
  EXPECT_LT(with.worst_heading_rad, 0.3 * without.worst_heading_rad)
      << "with " << with.worst_heading_rad << " rad, without " << without.worst_heading_rad << " rad";
  EXPECT_EQ(without.counters.gyro_factors, 0u);
  // Every node interval after the first node: 400 at 10 Hz over 40 s.
  EXPECT_GE(with.counters.gyro_factors, 395u);
  EXPECT_LE(with.counters.gyro_intervals_uncovered, 1u);
}

TEST(FusionGyroFactor, ABiasEntersTheHeadingNoMoreThanItsIntegral) {
  // 10 degrees/hour about z (the simulator's tactical-grade unit, 1 sigma) is 0.05 mrad/s: 1 mrad
  // over the 20 s gap, which the factor takes as it comes (nothing estimates the bias). Measured:
  // 2.4 mrad worst with it, 2.7 without it, 48 without the factor.
  const double bias = 10.0 / 3600.0 * M_PI / 180.0;
  const LidarAloneRun without = run_lidar_alone(false), unbiased = run_lidar_alone(true);
  const LidarAloneRun biased = run_lidar_alone(true, Eigen::Vector3d(0.0, 0.0, bias));
  EXPECT_LT(biased.worst_heading_rad, unbiased.worst_heading_rad + 1.5 * bias * 20.0);
  EXPECT_LT(biased.worst_heading_rad, 0.3 * without.worst_heading_rad)
      << "biased gyro " << biased.worst_heading_rad << " rad, without " << without.worst_heading_rad << " rad";
}

TEST(FusionGyroFactor, IntervalsTheSamplesDoNotCoverGetNoFactor) {
  // At 10 Hz the samples lie 0.1 s apart, beyond the buffer's 0.05 s gap: no interval is covered,
  // and the fusion runs as without the gyro.
  const LidarAloneRun sparse = run_lidar_alone(true, Eigen::Vector3d::Zero(), 10.0);
  const LidarAloneRun without = run_lidar_alone(false);
  EXPECT_EQ(sparse.counters.gyro_factors, 0u);
  EXPECT_GE(sparse.counters.gyro_intervals_uncovered, 395u);
  EXPECT_DOUBLE_EQ(sparse.worst_heading_rad, without.worst_heading_rad);
}

}  // namespace
}  // namespace deckloc::test
