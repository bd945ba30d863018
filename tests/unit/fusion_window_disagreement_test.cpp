// The window disagreement test (window_disagreement_test.hpp): the two odometries' motions composed
// over the last intervals, so that a small bias of every interval, inside the per-interval gate,
// is seen once it has added up; alone and inside the fusion.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "estimation/fusion/window_disagreement_test.hpp"
#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

constexpr int kCamera = static_cast<int>(fu::Sensor::kCamera);
constexpr int kLidar = static_cast<int>(fu::Sensor::kLidar);
constexpr int kWindow = 10;
constexpr double kGateZ = 3.09;
constexpr double kUnobserved = 1e3;

Eigen::Isometry3d forward(double metres) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = metres;
  return T;
}

fu::Matrix6d isotropic(double sigma_translation, double sigma_rotation) {
  fu::Matrix6d c = fu::Matrix6d::Zero();
  c.diagonal() << Eigen::Vector3d::Constant(sigma_translation * sigma_translation),
      Eigen::Vector3d::Constant(sigma_rotation * sigma_rotation);
  return c;
}

fu::OdometryErrorConfig no_model_noise() {
  fu::OdometryErrorConfig e;
  e.pose_sigma_translation_m = e.pose_sigma_rotation_rad = 0;
  e.drift_translation_m_per_sqrt_s = e.drift_rotation_rad_per_sqrt_s = 0;
  return e;
}

// A lidar 1 cm per interval short of the camera's 20 cm, reporting 1 cm (the camera 2 mm): one
// interval is a 1-sigma disagreement, ten a 3.2-sigma one on the 1 dof it is along.
TEST(WindowDisagreementTest, ABiasInsideThePerIntervalGateFailsOnceItHasAddedUp) {
  fu::WindowDisagreementTest w(kWindow, kGateZ, kUnobserved, no_model_noise(), no_model_noise());
  const fu::Matrix6d visual_cov = isotropic(0.002, 1e-4), lidar_cov = isotropic(0.01, 1e-3);
  const double interval_chi2 = fu::disagreement_of(forward(0.2), visual_cov, forward(0.19), lidar_cov, kUnobserved).chi2;
  EXPECT_LT(interval_chi2, fu::chi_square_quantile(6, kGateZ));
  for (int i = 0; i < kWindow - 1; ++i) {
    w.add(0.1, forward(0.2), visual_cov, forward(0.19), lidar_cov);
    EXPECT_FALSE(w.test().tested) << "not a full window after " << i + 1 << " intervals";
  }
  w.add(0.1, forward(0.2), visual_cov, forward(0.19), lidar_cov);
  const fu::WindowDisagreement r = w.test();
  ASSERT_TRUE(r.tested);
  EXPECT_NEAR(r.chi2, kWindow * interval_chi2, 1e-6 * r.chi2) << "pure translations add up exactly";
  EXPECT_EQ(r.dof, 6);
  // 10 cm over 10 intervals against sqrt(10) x 1.02 cm: chi2 9.6, under the 6-dof gate...
  EXPECT_FALSE(r.failed()) << r.chi2 << " / " << r.threshold;
  // ...which 2 cm per interval fails (chi2 38), and the lidar, whose covariance explains most of
  // it, is the likelier one in error.
  w.clear();
  EXPECT_EQ(w.size(), 0u);
  for (int i = 0; i < kWindow; ++i) w.add(0.1, forward(0.2), visual_cov, forward(0.18), lidar_cov);
  const fu::WindowDisagreement biased = w.test();
  EXPECT_TRUE(biased.failed()) << biased.chi2 << " / " << biased.threshold;
  EXPECT_FALSE(biased.visual_likelier);
  // Only the newest kWindow intervals count: agreeing ones push the bias out.
  for (int i = 0; i < kWindow; ++i) w.add(0.1, forward(0.2), visual_cov, forward(0.2), lidar_cov);
  EXPECT_NEAR(w.test().chi2, 0.0, 1e-9);
}

TEST(WindowDisagreementTest, TheErrorModelsWidenTheGateWithTheWindowsSpan) {
  // The same 2 cm per interval, with the lidar's configured random walk of 0.035 m/sqrt(s): over
  // 1 s it adds 3.5 cm of sigma, and the window no longer fails.
  fu::OdometryErrorConfig lidar = no_model_noise();
  lidar.drift_translation_m_per_sqrt_s = 0.035;
  fu::WindowDisagreementTest with_walk(kWindow, kGateZ, kUnobserved, no_model_noise(), lidar);
  fu::WindowDisagreementTest without(kWindow, kGateZ, kUnobserved, no_model_noise(), no_model_noise());
  const fu::Matrix6d visual_cov = isotropic(0.002, 1e-4), lidar_cov = isotropic(0.01, 1e-3);
  for (int i = 0; i < kWindow; ++i) {
    with_walk.add(0.1, forward(0.2), visual_cov, forward(0.18), lidar_cov);
    without.add(0.1, forward(0.2), visual_cov, forward(0.18), lidar_cov);
  }
  EXPECT_TRUE(without.test().failed());
  EXPECT_FALSE(with_walk.test().failed()) << with_walk.test().chi2 << " / " << with_walk.test().threshold;
  const double window_variance = kWindow * (0.01 * 0.01 + 0.002 * 0.002);
  EXPECT_NEAR(with_walk.test().chi2, 0.2 * 0.2 / (window_variance + 0.035 * 0.035 * kWindow * 0.1), 1e-6);
}

TEST(WindowDisagreementTest, OffWhenItsWindowIsZero) {
  fu::WindowDisagreementTest w(0, kGateZ, kUnobserved, no_model_noise(), no_model_noise());
  for (int i = 0; i < 40; ++i) w.add(0.1, forward(0.2), isotropic(0.002, 1e-4), forward(0.0), isotropic(0.01, 1e-3));
  EXPECT_FALSE(w.test().tested);
}

// In the fusion: from 8 s to 12 s the lidar's motions come out 2 cm per scan short along the
// direction of travel (the lidar odometry leaving a degenerate stretch too slow), while it reports
// 1 cm: two sigma of one interval, inside that gate and the motion model's, so only the window
// test sees it.
std::vector<StreamEvent> streams_with_a_slow_lidar(const StreamOptions& o) {
  std::vector<StreamEvent> events = make_streams(o);
  for (StreamEvent& e : events) {
    if (e.m.kind != fu::MeasurementKind::kLidarScan || e.m.to_s < 8.0 || e.m.to_s > 12.0) continue;
    e.m.motion = e.m.motion * forward(-0.02);  // the lidar's x is the body's forward
  }
  return events;
}

// The largest distance between two fused trajectories' positions at the same nodes.
double largest_difference(const std::vector<fu::FusedPose>& a, const std::vector<fu::FusedPose>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_NEAR(a[i].stamp_s, b[i].stamp_s, 1e-9);
    worst = std::max(worst, (a[i].T_deck_body.translation() - b[i].T_deck_body.translation()).norm());
  }
  return worst;
}

StreamOptions slow_lidar_options() {
  StreamOptions o;
  o.duration_s = 20.0;
  o.lidar.sigma_translation_m = 0.01;
  o.lidar.sigma_rotation_rad = 0.001;
  return o;
}

TEST(FusionEstimator, ALidarSlowByTwoSigmaAnIntervalIsLeftOutByTheWindowTestAndReadmitted) {
  const StreamOptions o = slow_lidar_options();
  const std::vector<StreamEvent> events = streams_with_a_slow_lidar(o);
  fu::FusionConfig off = stream_fusion_config();
  off.disagreement_window_intervals = 0;
  fu::FusionEstimator without = make_estimator(off);
  const std::vector<fu::FusedPose> without_window = run_fusion(without, events);
  fu::FusionConfig config = stream_fusion_config();
  ASSERT_EQ(config.disagreement_window_intervals, kWindow);
  fu::FusionEstimator f = make_estimator(config);
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);

  int interval_gate_failures = 0;
  for (const fu::FusedPose& p : without_window) {
    if (p.sensors[kLidar].verdict == fu::SensorVerdict::kDisagreement) ++interval_gate_failures;
  }
  double first_out_s = 0, last_out_s = 0;
  bool readmitted = false;
  for (const fu::FusedPose& p : fused) {
    if (!p.sensors[kLidar].admitted && first_out_s == 0) {
      first_out_s = p.stamp_s;
      EXPECT_EQ(p.sensors[kLidar].verdict, fu::SensorVerdict::kWindowDisagreement);
      EXPECT_GT(p.sensors[kLidar].window_chi2, p.sensors[kLidar].window_chi2_threshold);
    }
    if (!p.sensors[kLidar].admitted) last_out_s = p.stamp_s;
    if (p.stamp_s > 14.0 && p.sensors[kLidar].admitted) readmitted = true;
    if (p.stamp_s > 1.0) {
      EXPECT_TRUE(p.sensors[kCamera].admitted) << p.stamp_s;  // (after the first interval's hysteresis)
    }
  }
  EXPECT_LE(interval_gate_failures, 2) << "the bias should be all but invisible to the per-interval gate";
  EXPECT_GT(first_out_s, 8.0);
  EXPECT_LT(first_out_s, 9.3) << "left out within a window and a bit of the bias starting";
  // Out while its window holds biased intervals, plus the re-admission hysteresis.
  EXPECT_GT(last_out_s, 11.5);
  EXPECT_LT(last_out_s, 12.0 + 0.1 * (kWindow + config.readmit_intervals) + 0.15);
  EXPECT_TRUE(readmitted);
  // Without the window test the fused pose follows the slow lidar: against the same fusion on the
  // clean streams, it falls behind by more than twice as much.
  fu::FusionEstimator clean = make_estimator(config), clean_off = make_estimator(off);
  const double behind = largest_difference(fused, run_fusion(clean, make_streams(o)));
  const double behind_without = largest_difference(without_window, run_fusion(clean_off, make_streams(o)));
  EXPECT_LT(behind, 0.5 * behind_without) << "with the window test " << behind << " m, without " << behind_without << " m";
}

TEST(FusionEstimator, TheWindowTestLeavesAgreeingOdometriesAlone) {
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_fusion(f, make_streams(slow_lidar_options()));
  int window_failures = 0, tested = 0;
  for (const fu::FusedPose& p : fused) {
    if (p.sensors[kLidar].window_chi2 > 0) ++tested;
    if (p.sensors[kLidar].verdict == fu::SensorVerdict::kWindowDisagreement ||
        p.sensors[kCamera].verdict == fu::SensorVerdict::kWindowDisagreement) {
      ++window_failures;
    }
  }
  EXPECT_GT(tested, 150);
  EXPECT_EQ(window_failures, 0);
}

}  // namespace
}  // namespace deckloc::test
