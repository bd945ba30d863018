// Stereo visual odometry end to end on images rendered by the deck simulator (the analytic
// FlatDeckWorld: textured non-skid deck, painted squares, crates, the moving sea beyond the deck
// edge): a known camera motion is recovered, steps in yaw rate stay tracked, a frozen frame is
// flagged, a pose hint re-anchors.
#include <gtest/gtest.h>

#include <cmath>

#include "estimation/geometry/rigid_transform.hpp"
#include "estimation/visual_odometry/visual_odometry.hpp"
#include "visual_odometry_rendered_deck.hpp"

namespace deckloc::est::vo {
namespace {

using namespace test;  // NOLINT: the rendered deck's helpers

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotation_angle(a.inverse() * b) * 180.0 / kPi;
}

TEST(VisualOdometryTracking, KnownCameraMotionRecoveredOnRenderedDeck) {
  const RenderedSequence& seq = deck_run();
  const sim::StereoCameraModel camera = small_camera();
  VisualOdometry vo(intrinsics_of(camera));
  const int n = static_cast<int>(seq.left.size());
  Eigen::Isometry3d chained = Eigen::Isometry3d::Identity();
  for (int k = 0; k < n; ++k) {
    const VoFrameResult r = vo.process(view(seq, k, k / kRate));
    if (k == 0) {
      EXPECT_EQ(r.reason, TrackingReason::kInitialised);
      EXPECT_GT(r.stereo_points, 150);
      continue;
    }
    ASSERT_EQ(r.health, TrackingHealth::kOk) << "frame " << k << ": " << to_string(r.reason)
                                             << " inliers " << r.inliers << " stereo " << r.stereo_points;
    chained = chained * r.T_prev_curr;
    // Frame-to-frame motion against the truth.
    const Eigen::Isometry3d truth_step = seq.T_D_c[static_cast<std::size_t>(k - 1)].inverse() * seq.T_D_c[static_cast<std::size_t>(k)];
    EXPECT_LT((r.T_prev_curr.translation() - truth_step.translation()).norm(), 0.02) << "frame " << k;
    EXPECT_GT(r.covariance.trace(), 0.0);
  }
  const Eigen::Isometry3d truth = seq.T_D_c.front().inverse() * seq.T_D_c.back();  // ~0.73 m, ~1.1 deg
  const VoFrameResult last = vo.process(view(seq, n - 1, n / kRate));  // repeat: frozen
  EXPECT_EQ(last.reason, TrackingReason::kFrozenFrame);
  const double distance = truth.translation().norm();
  ASSERT_GT(distance, 0.7);
  EXPECT_LT((chained.translation() - truth.translation()).norm(), 0.02 * distance)
      << chained.translation().transpose() << " vs " << truth.translation().transpose();
  EXPECT_LT(rotation_error_deg(chained, truth), 0.15);
}

TEST(VisualOdometryTracking, StepsInYawRateBeyondTheFirstSearchWindowStayTracked) {
  // An aircraft's turn as the simulator drives it: the yaw rate steps from zero to 48 deg/s and
  // back. On each step the constant-velocity prediction is off by 1.6 deg, 25 px at this camera's
  // fx of 910 px, beyond the first 15 px window (level 0) but inside the wide one.
  const sim::StereoCameraModel camera = small_camera();
  const double step = 1.6 * kPi / 180.0;
  const RenderedSequence seq = render_yaw_rate_steps({0.0, 0.0, 2.5}, 0.0, 6, 10, step, camera);
  ASSERT_GT(step * camera.fx(), VisualOdometryConfig{}.search.radius_px);
  VisualOdometry vo(intrinsics_of(camera));
  Eigen::Isometry3d chained = Eigen::Isometry3d::Identity();
  for (int k = 0; k < static_cast<int>(seq.left.size()); ++k) {
    const VoFrameResult r = vo.process(view(seq, k, k / kRate));
    if (k == 0) continue;
    ASSERT_NE(r.health, TrackingHealth::kLost) << "frame " << k << ": " << to_string(r.reason)
                                               << " inliers " << r.inliers;
    chained = chained * r.T_prev_curr;
  }
  const Eigen::Isometry3d truth = seq.T_D_c.front().inverse() * seq.T_D_c.back();  // 1.4 m, 16 deg
  EXPECT_LT((chained.translation() - truth.translation()).norm(), 0.02 * truth.translation().norm())
      << chained.translation().transpose() << " vs " << truth.translation().transpose();
  EXPECT_LT(rotation_error_deg(chained, truth), 0.15);
}

TEST(VisualOdometryTracking, FrozenFrameFlaggedAndTrackingResumesWithoutJump) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()));
  EXPECT_EQ(vo.process(view(seq, 0, 0.0)).reason, TrackingReason::kInitialised);
  EXPECT_EQ(vo.process(view(seq, 1, 1 / kRate)).health, TrackingHealth::kOk);
  EXPECT_EQ(vo.process(view(seq, 2, 2 / kRate)).health, TrackingHealth::kOk);
  // The driver repeats frame 2 for three periods (new stamps, identical pixels).
  for (int k = 3; k <= 5; ++k) {
    const VoFrameResult r = vo.process(view(seq, 2, k / kRate));
    EXPECT_EQ(r.health, TrackingHealth::kLost);
    EXPECT_EQ(r.reason, TrackingReason::kFrozenFrame);
    // The pose reported meanwhile coasts on the motion, it does not stand still: a pose held at
    // frame 2 would be 6.7 cm off at frame 3 and 20 cm at frame 5; coasting through the shake
    // (1 cm at 20 rad/s) stays within 4 cm.
    const Eigen::Isometry3d truth_k = seq.T_D_c[0].inverse() * seq.T_D_c[static_cast<std::size_t>(k)];
    EXPECT_LT((r.T_w_c.translation() - truth_k.translation()).norm(), 0.04) << "frame " << k;
  }
  // Frame 6 arrives: the prediction spans the gap and tracking goes on, the pose is right, and
  // the motion reported spans the gap too (from frame 2, the last one that moved the odometry).
  const VoFrameResult r = vo.process(view(seq, 6, 6 / kRate));
  EXPECT_EQ(r.health, TrackingHealth::kOk) << to_string(r.reason);
  const Eigen::Isometry3d truth = seq.T_D_c[0].inverse() * seq.T_D_c[6];
  EXPECT_LT((r.T_w_c.translation() - truth.translation()).norm(), 0.03);
  EXPECT_DOUBLE_EQ(r.prev_stamp_s, 2 / kRate);
  const Eigen::Isometry3d truth_gap = seq.T_D_c[2].inverse() * seq.T_D_c[6];
  EXPECT_LT((r.T_prev_curr.translation() - truth_gap.translation()).norm(), 0.02);
}

TEST(VisualOdometryTracking, PoseHintReanchorsTheOdometry) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()));
  vo.process(view(seq, 0, 0.0));
  vo.process(view(seq, 1, 1 / kRate));
  // The fusion says where frame 2 really is, in the deck frame.
  vo.reset_to(seq.T_D_c[2]);
  const VoFrameResult r2 = vo.process(view(seq, 2, 2 / kRate));
  EXPECT_EQ(r2.reason, TrackingReason::kInitialised);
  EXPECT_TRUE(r2.T_w_c.isApprox(seq.T_D_c[2], 1e-12));
  VoFrameResult r;
  for (int k = 3; k <= 8; ++k) r = vo.process(view(seq, k, k / kRate));
  EXPECT_EQ(r.health, TrackingHealth::kOk);
  EXPECT_LT((r.T_w_c.translation() - seq.T_D_c[8].translation()).norm(), 0.03);
}

TEST(VisualOdometryTracking, MovingSeaInViewDoesNotDragThePose) {
  // Near the port deck edge looking out to sea: the water (flowing at 10 m/s) fills the upper
  // part of the image, the deck the lower part.
  static const RenderedSequence seq = render({0.0, 28.0, 2.5}, 0.5, 8);
  VisualOdometry vo(intrinsics_of(small_camera()));
  Eigen::Isometry3d chained = Eigen::Isometry3d::Identity();
  for (int k = 0; k < static_cast<int>(seq.left.size()); ++k) {
    const VoFrameResult r = vo.process(view(seq, k, k / kRate));
    if (k > 0) {
      ASSERT_NE(r.health, TrackingHealth::kLost) << "frame " << k << ": " << to_string(r.reason);
      chained = chained * r.T_prev_curr;
    }
  }
  const Eigen::Isometry3d truth = seq.T_D_c.front().inverse() * seq.T_D_c.back();
  EXPECT_LT((chained.translation() - truth.translation()).norm(), 0.03 * truth.translation().norm() + 0.01);
  EXPECT_LT(rotation_error_deg(chained, truth), 0.2);
}

TEST(VisualOdometryTracking, KittiGeometryWorksUnchanged) {
  // A KITTI-like rig: 1241 x 376, fx ~718 px, 54 cm baseline (calib.txt P0/P1 of sequence 00).
  sim::StereoCameraModel kitti;
  kitti.width_px = 1241;
  kitti.height_px = 376;
  kitti.cx_px = 607.19;
  kitti.cy_px = 185.22;
  kitti.baseline_m = 0.5372;
  kitti.pixel_pitch_um = kitti.focal_length_mm * 1e3 / 718.856;
  static const RenderedSequence seq = render({0.0, 0.0, 1.7}, 0.0, 6, kitti);
  VisualOdometry vo(intrinsics_of(kitti));
  Eigen::Isometry3d chained = Eigen::Isometry3d::Identity();
  for (int k = 0; k < static_cast<int>(seq.left.size()); ++k) {
    const VoFrameResult r = vo.process(view(seq, k, k / kRate));
    if (k > 0) {
      ASSERT_EQ(r.health, TrackingHealth::kOk) << "frame " << k << ": " << to_string(r.reason);
      chained = chained * r.T_prev_curr;
    }
  }
  const Eigen::Isometry3d truth = seq.T_D_c.front().inverse() * seq.T_D_c.back();
  EXPECT_LT((chained.translation() - truth.translation()).norm(), 0.02 * truth.translation().norm());
  EXPECT_LT(rotation_error_deg(chained, truth), 0.15);
}

}  // namespace
}  // namespace deckloc::est::vo
