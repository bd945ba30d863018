// Stereo visual odometry end to end on images rendered by the deck simulator (the analytic
// FlatDeckWorld: textured non-skid deck, painted squares, crates, the moving sea beyond the deck
// edge): a known camera motion is recovered, a frozen frame is flagged, a pose hint re-anchors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "estimation/geometry/rigid_transform.hpp"
#include "estimation/visual_odometry/visual_odometry.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sensors/test_support/flat_deck_world.hpp"

namespace deckloc::est::vo {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate = 30.0;

sim::StereoCameraModel small_camera() {  // the deck camera at 1/3 size (640x360): same field of view
  return sim::StereoCameraModel{}.scaled(1.0 / 3.0);
}

StereoIntrinsics intrinsics_of(const sim::StereoCameraModel& c) {
  StereoIntrinsics K;
  K.fx = c.fx();
  K.fy = c.fy();
  K.cx = c.cx_px;
  K.cy = c.cy_px;
  K.baseline_m = c.baseline_m;
  return K;
}

// Optical frame at `position` looking along heading `yaw` (from D's x), pitched down.
Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position, double yaw, double pitch_down) {
  const Eigen::Vector3d forward(std::cos(yaw) * std::cos(pitch_down), std::sin(yaw) * std::cos(pitch_down),
                                -std::sin(pitch_down));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0.0);
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(2) = forward;
  R.col(1) = forward.cross(right);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position;
  return T;
}

const sim::testing::FlatDeckWorld& world() {
  static const sim::testing::FlatDeckWorld w = [] {
    sim::testing::FlatDeckWorld deck;
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> x(-20, 40), y(-15, 39.5), s(0.15, 0.6), a(0, kPi);
    for (int i = 0; i < 150; ++i) deck.markers.push_back({{x(rng), y(rng)}, s(rng), a(rng)});
    deck.add_box("crate_a", {14.0, -3.0, 0.0}, {15.5, -1.0, 1.5});
    deck.add_box("crate_b", {20.0, 4.0, 0.0}, {21.0, 6.0, 2.0});
    deck.add_box("crate_c", {18.0, 30.0, 0.0}, {19.0, 31.0, 1.2});
    return deck;
  }();
  return w;
}

struct RenderedSequence {
  std::vector<cv::Mat> left, right;
  std::vector<Eigen::Isometry3d> T_D_c;
};

// `frames` pairs along a gentle curve at 2 m/s, starting at `start` with heading `yaw0`.
RenderedSequence render(const Eigen::Vector3d& start, double yaw0, int frames,
                        const sim::StereoCameraModel& camera = small_camera()) {
  sim::StereoRenderer renderer(camera);
  const std::size_t pixels = static_cast<std::size_t>(camera.width_px) * camera.height_px;
  hal::ImageBuffer l(pixels), r(pixels);
  RenderedSequence seq;
  for (int k = 0; k < frames; ++k) {
    const double t = k / kRate;
    const double yaw = yaw0 + 0.05 * t;  // ~3 deg/s turn
    const Eigen::Vector3d p = start + 2.0 * t * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0) +
                              Eigen::Vector3d(0.0, 0.0, 0.01 * std::sin(20.0 * t));  // a little shake
    const Eigen::Isometry3d T = camera_pose(p, yaw, 0.12 + 0.003 * std::sin(15.0 * t));
    sim::SeaSurface sea;
    sea.time_s = t;
    renderer.render(world(), sea, T, sim::SceneLighting{}, 100 + static_cast<std::uint64_t>(k), l, r);
    seq.left.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, l.data()).clone());
    seq.right.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, r.data()).clone());
    seq.T_D_c.push_back(T);
  }
  return seq;
}

const RenderedSequence& deck_run() {
  static const RenderedSequence seq = render({0.0, 0.0, 2.5}, 0.0, 12);
  return seq;
}

StereoFrameView view(const RenderedSequence& s, int k, double stamp) {
  StereoFrameView v;
  v.left = s.left[static_cast<std::size_t>(k)];
  v.right = s.right[static_cast<std::size_t>(k)];
  v.stamp_s = stamp;
  return v;
}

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
  }
  // Frame 6 arrives: the prediction spans the gap and tracking goes on, the pose is right.
  const VoFrameResult r = vo.process(view(seq, 6, 6 / kRate));
  EXPECT_EQ(r.health, TrackingHealth::kOk) << to_string(r.reason);
  const Eigen::Isometry3d truth = seq.T_D_c[0].inverse() * seq.T_D_c[6];
  EXPECT_LT((r.T_w_c.translation() - truth.translation()).norm(), 0.03);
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
