// The knock detector of the live calibration (mount_step_detector.hpp): a 2 degree knock in one
// pair's rotation is taken with the stepped mount; a camera frame that goes wrong and comes back
// is not a knock; taxiing with the odometries' noise raises nothing; and the online calibration
// restarts at the knock with the pairs after it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "calibration_hand_eye_motions.hpp"
#include "estimation/calibration/mount_step_detector.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/online_hand_eye_calibration.hpp"

namespace deckloc {
namespace {

using est::calib::MotionPair;
using est::calib::MountStep;
using est::calib::MountStepDetector;

constexpr double kDeg = M_PI / 180.0;

// The knock of `extrinsic_shift`: 3 / -3 / 2.8 cm and 1.2 / -1.0 / 1.2 degrees (about 2).
Eigen::Isometry3d knocked(const Eigen::Isometry3d& X) {
  return est::calib::perturbed_extrinsic(
      X, (est::calib::Vector6() << 0.03, -0.03, 0.028, 1.2 * kDeg, -1.0 * kDeg, 1.2 * kDeg)
             .finished());
}

double rotation_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

// Taxiing pairs with the simulated odometries' rotation noise: 0.5 s pairs, 0.04 degrees per
// odometry (a pair's residual then ~0.06 degrees median, as on the simulated deck), turning by up
// to 1.1 degrees per pair (the scenarios' route turns by 45 degrees in ~18 s: 1.25 per pair).
test::MotionSpec taxiing(int pairs, unsigned seed) {
  test::MotionSpec spec;
  spec.pairs = pairs;
  spec.planar = true;
  spec.max_yaw_rad = 0.02;
  spec.shake_rad = 0.002;
  spec.seed = seed;
  return spec;
}
const test::MotionNoise kOdometryNoise{0.04 * kDeg / std::sqrt(3.0), 0.01};

// Pairs whose camera motion sees the mount go from X0 to X1 within pair `knock`: A = X0 B X1^-1.
std::vector<MotionPair> pairs_with_knock(const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X1,
                                         int knock, unsigned seed) {
  std::vector<MotionPair> before =
      test::synthetic_motion_pairs(X0, taxiing(60, seed), kOdometryNoise);
  std::vector<MotionPair> after =
      test::synthetic_motion_pairs(X1, taxiing(60, seed), kOdometryNoise);
  std::vector<MotionPair> pairs;
  for (int k = 0; k < 60; ++k) {
    MotionPair p =
        k < knock ? before[static_cast<std::size_t>(k)] : after[static_cast<std::size_t>(k)];
    if (k == knock) {
      // The same lidar motion; the camera's spans the knock (its noise as the others').
      const Eigen::Isometry3d noise =
          after[static_cast<std::size_t>(k)].A_camera *
          (X1 * after[static_cast<std::size_t>(k)].B_lidar * X1.inverse()).inverse();
      p.A_camera = noise * X0 * p.B_lidar * X1.inverse();
    }
    pairs.push_back(p);
  }
  return pairs;
}

TEST(MountStep, AKnockIsTakenWithTheSteppedMount) {
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar(), X1 = knocked(X0);
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<MotionPair> pairs = pairs_with_knock(X0, X1, 20, seed);
    MountStepDetector detector;
    int taken_at = -1;
    MountStep step;
    for (int k = 0; k < 60; ++k) {
      if (auto s = detector.add(pairs[static_cast<std::size_t>(k)], X0)) {
        ASSERT_LT(taken_at, 0) << "a second step";
        taken_at = k;
        step = *s;
      }
    }
    // Measured: the knock pair's residual is the knock (~2 degrees); taken two pairs after the
    // step's two-pair span, its rotation 0.10-0.12 degrees from the knocked mount (four noisy
    // motions of 0.04 degrees each).
    EXPECT_EQ(taken_at, 23) << "seed " << seed;
    EXPECT_NEAR(step.residual_rad, rotation_between(X1, X0), 0.1 * kDeg);
    EXPECT_LT(rotation_between(step.T_camera_lidar, X1), 0.2 * kDeg) << "seed " << seed;
    EXPECT_LT((step.T_camera_lidar.translation() - X1.translation()).norm(), 0.05)
        << "seed " << seed;
    EXPECT_EQ(step.t0_ns, pairs[20].t0_ns);
    EXPECT_EQ(step.t1_ns, pairs[21].t1_ns);
    EXPECT_EQ(step.pairs_after, 2u);
  }
}

TEST(MountStep, ACameraFrameThatComesBackIsNoKnock) {
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  std::vector<MotionPair> pairs = test::synthetic_motion_pairs(X, taxiing(60, 4), kOdometryNoise);
  // The camera's pose at the end of pair 20 is 1.5 degrees off: pair 20 ends there, pair 21 starts
  // there.
  const Eigen::Isometry3d glitch =
      test::make_pose(Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 1.5 * kDeg, 0));
  pairs[20].A_camera = pairs[20].A_camera * glitch;
  pairs[21].A_camera = glitch.inverse() * pairs[21].A_camera;
  MountStepDetector detector;
  bool candidate_seen = false;
  for (const MotionPair& p : pairs) {
    EXPECT_FALSE(detector.add(p, X).has_value());
    candidate_seen = candidate_seen || detector.has_candidate();
  }
  EXPECT_TRUE(candidate_seen);  // pair 20 was out of the gate; the span over 21 was not
}

TEST(MountStep, TaxiingWithTheOdometriesNoiseRaisesNothing) {
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  MountStepDetector detector;
  int candidates = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    for (const MotionPair& p :
         test::synthetic_motion_pairs(X, taxiing(60, 100 + seed), kOdometryNoise)) {
      EXPECT_FALSE(detector.add(p, X).has_value());
      candidates += detector.has_candidate() ? 1 : 0;
    }
    detector.reset();
  }
  EXPECT_EQ(candidates, 0);
}

TEST(MountStep, AnOdometryWhoseRotationGoesOnStrayingIsNoKnock) {
  // The lidar's rotation strays by 1.1 degrees in pair 20 and goes on straying by 0.6 degrees a
  // pair (as the lidar odometry's scan-to-scan motions did on nominal at full size): out of the
  // gate, and persisting, but no single step fits what follows.
  const Eigen::Isometry3d X = test::example_T_camera_lidar();
  std::vector<MotionPair> pairs = test::synthetic_motion_pairs(X, taxiing(60, 10), kOdometryNoise);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  pairs[20].B_lidar =
      pairs[20].B_lidar * test::make_pose(Eigen::Vector3d::Zero(), 1.1 * kDeg * axis);
  for (int k = 21; k < 26; ++k) {
    pairs[static_cast<std::size_t>(k)].B_lidar =
        pairs[static_cast<std::size_t>(k)].B_lidar *
        test::make_pose(Eigen::Vector3d::Zero(), 0.6 * kDeg * axis);
  }
  MountStepDetector detector;
  bool candidate_seen = false;
  for (const MotionPair& p : pairs) {
    EXPECT_FALSE(detector.add(p, X).has_value());
    candidate_seen = candidate_seen || detector.has_candidate();
  }
  EXPECT_TRUE(candidate_seen);
}

TEST(MountStep, AStepNoMountSurvivesIsRefused) {
  // 20 degrees: the odometries failing, not a knock.
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar();
  const Eigen::Isometry3d X1 = est::calib::perturbed_extrinsic(
      X0, (est::calib::Vector6() << 0, 0, 0, 20 * kDeg, 0, 0).finished());
  MountStepDetector detector;
  for (const MotionPair& p : pairs_with_knock(X0, X1, 20, 7)) {
    EXPECT_FALSE(detector.add(p, X0).has_value());
  }
}

TEST(MountStep, NoSecondStepBeforeTheEstimateHasSettled) {
  // Two knocks 2.5 s apart: after the first step the next pairs' residuals would be the restarted
  // estimate's own error, so no candidate starts for the configured number of pairs; with none
  // required, both are taken.
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar(), X1 = knocked(X0), X2 = knocked(X1);
  std::vector<MotionPair> pairs = pairs_with_knock(X0, X1, 20, 8);
  const std::vector<MotionPair> second = pairs_with_knock(X1, X2, 25, 9);
  for (std::size_t k = 25; k < pairs.size(); ++k) pairs[k] = second[k];
  for (int between : {20, 0}) {
    est::calib::MountStepConfig config;
    config.pairs_between_steps = between;
    MountStepDetector detector(config);
    Eigen::Isometry3d X = X0;
    int steps = 0;
    for (const MotionPair& p : pairs) {
      if (auto step = detector.add(p, X)) {
        X = step->T_camera_lidar;
        ++steps;
      }
    }
    EXPECT_EQ(steps, between > 0 ? 1 : 2) << "pairs between steps " << between;
  }
}

TEST(MountStep, AGapBetweenPairsDropsTheCandidate) {
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar(), X1 = knocked(X0);
  std::vector<MotionPair> pairs = pairs_with_knock(X0, X1, 20, 5);
  for (std::size_t k = 21; k < pairs.size(); ++k) {  // the camera was lost after the knock pair
    pairs[k].t0_ns += 1'000'000'000;
    pairs[k].t1_ns += 1'000'000'000;
  }
  MountStepDetector detector;
  for (const MotionPair& p : pairs) EXPECT_FALSE(detector.add(p, X0).has_value());
}

TEST(MountStep, OffDetectsNothing) {
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar(), X1 = knocked(X0);
  est::calib::MountStepConfig off;
  off.gate_rad = 0;
  MountStepDetector detector(off);
  for (const MotionPair& p : pairs_with_knock(X0, X1, 20, 6))
    EXPECT_FALSE(detector.add(p, X0).has_value());
}

// The online calibration fed camera and lidar motions at their rates through a knock: the tracker
// restarts at the knocked mount at once, and the window holds only the pairs after it.
TEST(MountStep, TheOnlineCalibrationRestartsAtTheKnock) {
  constexpr std::int64_t kNsPerS = 1'000'000'000, kCamera = kNsPerS / 30, kLidar = kNsPerS / 10;
  constexpr double kKnockS = 20.05;
  const Eigen::Isometry3d X0 = test::example_T_camera_lidar(), X1 = knocked(X0);
  // Taxiing with a little roll and pitch, in the lidar's odometry world.
  auto lidar_pose = [](double t) {
    return test::make_pose(
        Eigen::Vector3d(2.0 * t, 0.5 * std::sin(t / 4.0), 0.01 * std::sin(3.0 * t)),
        Eigen::Vector3d(0.004 * std::sin(2.1 * t), 0.003 * std::sin(1.7 * t),
                        0.05 * std::sin(t / 5.0)));
  };
  auto mount = [&](double t) { return t < kKnockS ? X0 : X1; };
  est::calib::OnlineHandEyeCalibration c(X0);
  std::int64_t steps_seen_at = -1;
  for (std::int64_t t = 0; t < 30 * kNsPerS; t += kCamera) {
    const double ta = static_cast<double>(t) / kNsPerS,
                 tb = static_cast<double>(t + kCamera) / kNsPerS;
    // The camera's motion T_c(a)_c(b) = X(a) T_l(a)_l(b) X(b)^-1.
    c.add_camera_motion(t, t + kCamera,
                        mount(ta) * lidar_pose(ta).inverse() * lidar_pose(tb) * mount(tb).inverse(),
                        true);
    if ((t + kCamera) % kLidar < kCamera) {
      const std::int64_t l1 = (t + kCamera) / kLidar * kLidar;
      const double la = static_cast<double>(l1 - kLidar) / kNsPerS,
                   lb = static_cast<double>(l1) / kNsPerS;
      c.add_lidar_motion(l1 - kLidar, l1, lidar_pose(la).inverse() * lidar_pose(lb), true);
    }
    if ((t + kCamera) % kNsPerS < kCamera) {
      const auto u = c.solve();
      if (u && u->mount_step && steps_seen_at < 0) {
        steps_seen_at = t + kCamera;
        EXPECT_EQ(u->pairs, u->mount_step->pairs_after);
        EXPECT_LT(rotation_between(u->state.estimate.T_camera_lidar, X1), 0.01 * kDeg);
      }
    }
  }
  ASSERT_GT(steps_seen_at, 0) << "no knock taken";
  // The step is confirmed two pairs after its span (~2 s after the knock) and taken by the next
  // solve (once a second).
  EXPECT_LE(static_cast<double>(steps_seen_at) / kNsPerS - kKnockS, 3.5);
  EXPECT_EQ(c.counters().mount_steps, 1u);
  EXPECT_EQ(c.state().changes_detected, 1);
  EXPECT_LT(rotation_between(c.state().estimate.T_camera_lidar, X1), 0.05 * kDeg);
}

}  // namespace
}  // namespace deckloc
