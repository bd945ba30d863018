// The gyro as the third witness (gyro_rotation_buffer.hpp) and the camera-mount step it shows
// (camera_mount_step.hpp): alone, and inside the fusion on streams whose camera mount is knocked.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/fusion/camera_mount_step.hpp"
#include "estimation/fusion/gyro_rotation_buffer.hpp"
#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

constexpr int kCamera = static_cast<int>(fu::Sensor::kCamera);
constexpr int kLidar = static_cast<int>(fu::Sensor::kLidar);
// Per-interval covariances for the tracker alone: the camera's 2 mm and 0.1 mrad, the lidar's
// 1 cm and 0.1 mrad (its rotation error, composed, is what limits how soon a mount is told apart).
const fu::Matrix6d kCameraCovariance = (fu::Vector6d() << 4e-6, 4e-6, 4e-6, 1e-8, 1e-8, 1e-8).finished().asDiagonal();
const fu::Matrix6d kLidarCovariance = (fu::Vector6d() << 1e-4, 1e-4, 1e-4, 1e-8, 1e-8, 1e-8).finished().asDiagonal();

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(GyroRotationBuffer, ComposesTheHeldRatesOverAnInterval) {
  fu::GyroRotationBuffer b(256, 0.05);
  for (const fu::GyroSample& s : gyro_of_truth(2.0)) b.add(s);
  const std::optional<Eigen::Matrix3d> R = b.rotation_between(0.5, 0.9);
  ASSERT_TRUE(R);
  const Eigen::Matrix3d truth = truth_at(0.5).linear().transpose() * truth_at(0.9).linear();
  EXPECT_LT(angle_between(*R, truth), 1e-9);
  // Between sample times the last rate is held: close, not exact.
  const std::optional<Eigen::Matrix3d> between = b.rotation_between(0.505, 0.905);
  ASSERT_TRUE(between);
  EXPECT_LT(angle_between(*between, truth_at(0.505).linear().transpose() * truth_at(0.905).linear()), 1e-5);
}

TEST(GyroRotationBuffer, SaysNothingAcrossAGapOrBeyondItsSamples) {
  fu::GyroRotationBuffer b(256, 0.05);
  for (const fu::GyroSample& s : gyro_of_truth(2.0)) {
    if (s.t_s > 1.0 && s.t_s < 1.2) continue;  // 0.2 s without samples
    b.add(s);
  }
  EXPECT_TRUE(b.rotation_between(0.8, 0.95));
  EXPECT_FALSE(b.rotation_between(0.9, 1.3)) << "across the gap";
  EXPECT_FALSE(b.rotation_between(2.5, 3.5)) << "after the latest sample";
  b.add({0.3, Eigen::Vector3d::Zero()});
  EXPECT_EQ(b.out_of_order(), 1u);
  // Fixed capacity: the oldest samples go.
  fu::GyroRotationBuffer small(20, 0.05);
  for (const fu::GyroSample& s : gyro_of_truth(2.0)) small.add(s);
  EXPECT_EQ(small.size(), 20u);
  EXPECT_FALSE(small.rotation_between(0.5, 0.6));
}

// The tracker on exact motions: the body drives forward and turns; the camera (mount X) is knocked
// to X' = X·Δ over two intervals.
struct KnockCase {
  Eigen::Isometry3d X = camera_mount();
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  KnockCase() {
    delta.linear() = est::rotation_from_rpy(0.021, -0.017, 0.021);  // 1.2, -1.0, 1.2 degrees
    delta.translation() = Eigen::Vector3d(0.03, -0.03, 0.028);
  }
  Eigen::Isometry3d mount_at(double t) const { return t >= 10.2 ? X * delta : t > 10.0 ? X * fu::exp_of(0.5 * fu::log_of(delta)) : X; }
  // The camera's motion over [t0, t1] in the body frame through the mount `assumed`.
  Eigen::Isometry3d camera_motion(double t0, double t1, const Eigen::Isometry3d& assumed) const {
    const Eigen::Isometry3d C = mount_at(t0).inverse() * truth_at(t0).inverse() * truth_at(t1) * mount_at(t1);
    return assumed * C * assumed.inverse();
  }
  static Eigen::Isometry3d body_motion(double t0, double t1) { return truth_at(t0).inverse() * truth_at(t1); }
};

// The tracker with the mount it moves and the events it reported, fed one interval at a time.
struct TrackedMount {
  fu::CameraMountStepTracker tracker{fu::CameraMountStepConfig{}};
  Eigen::Isometry3d mount;
  std::vector<fu::MountStepEvent> events;
  explicit TrackedMount(const Eigen::Isometry3d& start) : mount(start) {}
  void feed(bool blamed, const Eigen::Isometry3d& camera, const Eigen::Isometry3d& lidar,
            const fu::GyroRotation* gyro = nullptr, const fu::Matrix6d& lidar_covariance = kLidarCovariance) {
    fu::MountStepEvent e;
    if (const std::optional<Eigen::Isometry3d> c =
            tracker.update(blamed, &camera, &lidar, kCameraCovariance, lidar_covariance, e, gyro)) {
      mount = *c * mount;
    }
    if (e != fu::MountStepEvent::kNone) events.push_back(e);
  }
};

TEST(CameraMountStepTracker, TakesTheStepFromTheKnockAndConfirmsIt) {
  const KnockCase k;
  TrackedMount t(k.X);
  for (int i = 90; i < 300; ++i) {
    const double t0 = 0.1 * i, t1 = 0.1 * (i + 1);
    const bool knock = t1 > 10.0 + 1e-9 && t0 < 10.2 - 1e-9;
    t.feed(knock, k.camera_motion(t0, t1, t.mount), KnockCase::body_motion(t0, t1));
  }
  ASSERT_EQ(t.events.size(), 2u);
  EXPECT_EQ(t.events[0], fu::MountStepEvent::kStepApplied);
  EXPECT_EQ(t.events[1], fu::MountStepEvent::kStepConfirmed);
  EXPECT_NEAR(t.tracker.trial_chi2_with_step(), 0.0, 1e-9) << "exact motions through the exact mount";
  EXPECT_GT(t.tracker.trial_chi2_without_step(), fu::CameraMountStepConfig{}.trial_chi2_margin);
  const Eigen::Isometry3d truth = k.X * k.delta;
  EXPECT_LT((t.mount.translation() - truth.translation()).norm(), 1e-9);
  EXPECT_LT(angle_between(t.mount.linear(), truth.linear()), 1e-9);
}

TEST(CameraMountStepTracker, TheGyroSetsTheStepsRotationWhereTheLidarsIsNoisier) {
  // The lidar's rotation errs by 2 mrad per interval about each axis (as it reports), the gyro's
  // by the arbiter's 0.6 mrad per interval about z and 3.5 about x and y: the step's yaw, which
  // turns every later camera translation, comes from the gyro. RMS over 20 draws of the lidar's
  // noise: without the gyro ~3.5 mrad (three intervals of 2 mrad), with it ~17 % of that
  // (measured: 3.7 and 0.62 mrad).
  const KnockCase k;
  const fu::GyroArbiterConfig g;
  const fu::Matrix6d lidar_covariance = (fu::Vector6d() << 1e-4, 1e-4, 1e-4, 4e-6, 4e-6, 4e-6).finished().asDiagonal();
  const Eigen::Matrix3d truth = (k.X * k.delta).linear();
  // The mount's error about the body's vertical (rotation vector in the body frame, z).
  auto yaw_error = [&](const Eigen::Isometry3d& mount) {
    const Eigen::AngleAxisd e(mount.linear() * truth.transpose());
    return e.angle() * e.axis().z();
  };
  constexpr int kDraws = 20;
  double with_sq = 0, without_sq = 0;
  for (unsigned seed = 1; seed <= kDraws; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 0.002);
    TrackedMount with(k.X), without(k.X);
    for (int i = 95; i < 106; ++i) {
      const double t0 = 0.1 * i, t1 = 0.1 * (i + 1);
      const bool knock = t1 > 10.0 + 1e-9 && t0 < 10.2 - 1e-9;
      const Eigen::Isometry3d body = KnockCase::body_motion(t0, t1);
      const Eigen::Isometry3d lidar = body * fu::exp_of((fu::Vector6d() << 0, 0, 0, n(rng), n(rng), n(rng)).finished());
      fu::GyroRotation gyro;
      gyro.rotation = body.linear();
      gyro.sigma = Eigen::Vector3d(g.deck_rate_error_horizontal_radps, g.deck_rate_error_horizontal_radps,
                                   g.deck_rate_error_vertical_radps) * 0.1;
      with.feed(knock, k.camera_motion(t0, t1, with.mount), lidar, &gyro, lidar_covariance);
      without.feed(knock, k.camera_motion(t0, t1, without.mount), lidar, nullptr, lidar_covariance);
    }
    ASSERT_EQ(with.events.size(), 1u);
    ASSERT_EQ(without.events.size(), 1u);
    with_sq += std::pow(yaw_error(with.mount), 2) / kDraws;
    without_sq += std::pow(yaw_error(without.mount), 2) / kDraws;
  }
  const double with_rms = std::sqrt(with_sq), without_rms = std::sqrt(without_sq);
  EXPECT_GT(without_rms, 0.002);
  EXPECT_LT(with_rms, 0.3 * without_rms) << "with the gyro " << with_rms << " rad, without " << without_rms << " rad";
}

TEST(CameraMountStepTracker, UndoesAStepTheNextMotionsRefute) {
  // One bad visual interval (1 degree of yaw too much) that the gyro blamed, the mount untouched:
  // the step it suggests makes the following motions fit worse, and is undone.
  const KnockCase k;
  TrackedMount t(k.X);
  for (int i = 0; i < 200; ++i) {
    const double t0 = 0.1 * i, t1 = 0.1 * (i + 1);
    const bool bad = i == 5;
    const Eigen::Isometry3d body = KnockCase::body_motion(t0, t1);
    Eigen::Isometry3d cam = t.mount * k.X.inverse() * body * k.X * t.mount.inverse();  // through t.mount
    if (bad) cam = cam * fu::exp_of((fu::Vector6d() << 0, 0, 0, 0, 0, 0.0175).finished());
    t.feed(bad, cam, body);
  }
  ASSERT_EQ(t.events.size(), 2u);
  EXPECT_EQ(t.events[0], fu::MountStepEvent::kStepApplied);
  EXPECT_EQ(t.events[1], fu::MountStepEvent::kStepUndone);
  EXPECT_NEAR(t.tracker.trial_chi2_without_step(), 0.0, 1e-9) << "the mount was never moved";
  EXPECT_LT((t.mount.translation() - k.X.translation()).norm(), 1e-9);
  EXPECT_LT(angle_between(t.mount.linear(), k.X.linear()), 1e-9);
}

TEST(CameraMountStepTracker, ACameraAtOddsForLongerIsNotAKnock) {
  const KnockCase k;
  fu::CameraMountStepTracker tracker{fu::CameraMountStepConfig{}};
  for (int i = 0; i < 30; ++i) {
    const double t0 = 0.1 * i, t1 = 0.1 * (i + 1);
    const Eigen::Isometry3d body = KnockCase::body_motion(t0, t1);
    const Eigen::Isometry3d cam = body * fu::exp_of((fu::Vector6d() << 0, 0, 0, 0, 0, 0.02).finished());
    fu::MountStepEvent e;
    EXPECT_FALSE(tracker.update(i < 8, &cam, &body, kCameraCovariance, kLidarCovariance, e)) << i;
    EXPECT_EQ(e, fu::MountStepEvent::kNone);
  }
}

constexpr double kKnockedRunS = 25.0;

// The test streams, with the camera's frames re-made through a mount knocked by 5 cm and 2
// degrees over 10.0-10.2 s.
std::vector<StreamEvent> knocked_streams(bool knocked = true) {
  const KnockCase k;
  StreamOptions o;
  o.duration_s = kKnockedRunS;
  o.lidar.sigma_translation_m = 0.01;
  o.lidar.sigma_rotation_rad = 0.001;
  std::vector<StreamEvent> events = make_streams(o);
  for (StreamEvent& e : events) {
    if (e.m.kind != fu::MeasurementKind::kVisualFrame || !knocked) continue;
    // The frame's noisy motion through the fixed mount, moved to the knocked mount's ends.
    e.m.motion = k.mount_at(e.m.from_s).inverse() * k.X * e.m.motion * k.X.inverse() * k.mount_at(e.m.to_s);
  }
  return events;
}

// The fusion on those streams, with the gyro of the truth or without it.
std::vector<fu::FusedPose> run_knocked(fu::FusionEstimator& f, bool with_gyro, bool knocked = true) {
  const std::vector<StreamEvent> events = knocked_streams(knocked);
  return with_gyro ? run_fusion_with_gyro(f, events, gyro_of_truth(kKnockedRunS)) : run_fusion(f, events);
}

TEST(FusionEstimator, TheGyroBlamesAKnockedCameraAndItsMountIsFollowed) {
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_knocked(f, true);
  fu::FusionEstimator blind = make_estimator();
  const std::vector<fu::FusedPose> without = run_knocked(blind, false);
  int gyro_blamed = 0, lidar_blamed = 0;
  for (const fu::FusedPose& p : fused) {
    if (p.sensors[kCamera].verdict == fu::SensorVerdict::kGyroDisagreement) {
      ++gyro_blamed;
      EXPECT_GT(p.sensors[kCamera].gyro_chi2, p.sensors[kCamera].gyro_chi2_threshold);
      EXPECT_LT(p.sensors[kLidar].gyro_chi2, p.sensors[kLidar].gyro_chi2_threshold);
      EXPECT_GT(p.stamp_s, 9.95) << "the interval before holds part of the frame the knock began in";
      EXPECT_LT(p.stamp_s, 10.35);
    }
    if (p.sensors[kLidar].verdict == fu::SensorVerdict::kDisagreement) ++lidar_blamed;
  }
  EXPECT_GE(gyro_blamed, 1);
  EXPECT_EQ(lidar_blamed, 0);
  EXPECT_EQ(f.counters().camera_mount_steps, 1u);
  EXPECT_EQ(f.counters().camera_mount_steps_undone, 0u);
  const KnockCase k;
  const Eigen::Isometry3d truth = k.X * k.delta;
  const Eigen::Isometry3d& followed = fused.back().T_body_camera;
  EXPECT_LT((followed.translation() - truth.translation()).norm(), 0.03);
  // From the lidar's motion over the knock's five intervals (1 mrad each per axis, composed).
  EXPECT_LT(angle_between(followed.linear(), truth.linear()), 0.008) << "within 0.45 degrees";
  // Without the gyro the camera's small covariance puts the blame on the lidar, the knock enters
  // the fused pose and the camera stays on its old mount.
  int blind_lidar_blamed = 0;
  for (const fu::FusedPose& p : without) {
    if (p.sensors[kLidar].verdict == fu::SensorVerdict::kDisagreement) ++blind_lidar_blamed;
  }
  EXPECT_GE(blind_lidar_blamed, 1);
  EXPECT_EQ(blind.counters().camera_mount_steps, 0u);
  // The knock itself (5 cm and 2 degrees 7 m ahead: 0.13 m) does not enter the fused pose: against
  // the same fusion on the streams without the knock, over the two seconds after it.
  fu::FusionEstimator clean_f = make_estimator(), clean_blind_f = make_estimator();
  const std::vector<fu::FusedPose> clean = run_knocked(clean_f, true, false);
  const std::vector<fu::FusedPose> clean_blind = run_knocked(clean_blind_f, false, false);
  auto moved_by_knock = [](const std::vector<fu::FusedPose>& a, const std::vector<fu::FusedPose>& b) {
    double worst = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      EXPECT_NEAR(a[i].stamp_s, b[i].stamp_s, 1e-9);
      if (a[i].stamp_s > 9.5 && a[i].stamp_s < 12.0) {
        worst = std::max(worst, (a[i].T_deck_body.translation() - b[i].T_deck_body.translation()).norm());
      }
    }
    return worst;
  };
  const double moved = moved_by_knock(fused, clean), moved_blind = moved_by_knock(without, clean_blind);
  EXPECT_GT(moved_blind, 0.08);
  EXPECT_LT(moved, 0.3 * moved_blind)
      << "with the gyro " << moved << " m, without " << moved_blind << " m";
}

// The worst error of the forward prediction's own step (after each measurement, as the service
// publishes it) over [t0, t1] on the knocked streams: the predicted pose seen from the latest fused
// node against the truth's motion over the same time, in the body frame.
double worst_prediction_step_error(fu::FusionEstimator& f, bool with_gyro, double t0, double t1) {
  const std::vector<fu::GyroSample> gyro = with_gyro ? gyro_of_truth(kKnockedRunS) : std::vector<fu::GyroSample>{};
  std::size_t g = 0;
  double worst = 0;
  fu::FusedPose latest;
  for (const StreamEvent& e : knocked_streams()) {
    while (g < gyro.size() && gyro[g].t_s <= e.stamp_s) f.add_gyro(gyro[g++]);
    f.add(e.m);
    while (f.pop_fused(latest)) {
    }
    const std::optional<fu::FusedPose> ahead = f.predicted();
    if (!ahead || ahead->stamp_s < t0 || ahead->stamp_s > t1) continue;
    const Eigen::Isometry3d step = latest.T_deck_body.inverse() * ahead->T_deck_body;
    const Eigen::Isometry3d truth = truth_at(latest.stamp_s).inverse() * truth_at(ahead->stamp_s);
    worst = std::max(worst, (step.translation() - truth.translation()).norm());
  }
  return worst;
}

TEST(FusionEstimator, TheForwardPredictionDoesNotRideAKnockTheGyroRefutes) {
  // Between the knock's first frame and the node that leaves the camera out, the prediction would
  // carry the frames' apparent motion (2 degrees 7 m ahead). Where the gyro refutes their
  // rotation, the node's motion goes on turned by the gyro. Measured: 6.6 mm worst with the gyro,
  // 35 mm without.
  fu::FusionEstimator f = make_estimator(), blind = make_estimator();
  const double with_gyro = worst_prediction_step_error(f, true, 9.9, 10.6);
  const double without = worst_prediction_step_error(blind, false, 9.9, 10.6);
  EXPECT_GT(without, 0.02);
  EXPECT_LT(with_gyro, 0.3 * without) << "with the gyro " << with_gyro << " m, without " << without << " m";
  // Before the knock the prediction is the camera's, with or without the gyro.
  fu::FusionEstimator f_before = make_estimator(), blind_before = make_estimator();
  EXPECT_NEAR(worst_prediction_step_error(f_before, true, 2.0, 9.9),
              worst_prediction_step_error(blind_before, false, 2.0, 9.9), 1e-6);
}

TEST(FusionEstimator, TheGyroDecidesNothingWhenTheOdometriesAgree) {
  fu::FusionEstimator f = make_estimator();
  StreamOptions o;
  o.duration_s = 25.0;
  for (const fu::FusedPose& p : run_fusion_with_gyro(f, make_streams(o), gyro_of_truth(o.duration_s))) {
    EXPECT_NE(p.sensors[kCamera].verdict, fu::SensorVerdict::kGyroDisagreement) << p.stamp_s;
    EXPECT_NE(p.sensors[kLidar].verdict, fu::SensorVerdict::kGyroDisagreement) << p.stamp_s;
    EXPECT_EQ(p.camera_mount_event, fu::MountStepEvent::kNone) << p.stamp_s;
  }
  EXPECT_EQ(f.counters().camera_mount_steps, 0u);
}

}  // namespace
}  // namespace deckloc::test
