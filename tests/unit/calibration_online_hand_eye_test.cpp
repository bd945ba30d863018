// The online hand-eye calibration (the live calibration task's core): motions streamed from two
// odometries at their own rates are chained, time-aligned and solved over a sliding window; the
// tracker converges to the true X, follows a mount shift, and nothing grows with the run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "calibration_hand_eye_motions.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/online_hand_eye_calibration.hpp"

namespace deckloc {
namespace {

using est::calib::OnlineHandEyeCalibration;
using est::calib::OnlineHandEyeConfig;

constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr std::int64_t kCameraPeriodNs = kNsPerS / 30;
constexpr std::int64_t kLidarPeriodNs = kNsPerS / 10;

// The lidar's path in its odometry world: forward with turns, rolling and pitching by 10-15 degrees
// over 7-9 s, heaving - rotation about every axis, so hand-eye observes all of X (planar taxiing
// does not: that is the observability report's business, tested in calibration_hand_eye_test).
Eigen::Isometry3d lidar_pose_at(double t) {
  const Eigen::Vector3d w(0.25 * std::sin(2 * M_PI * t / 7.0), 0.2 * std::sin(2 * M_PI * t / 9.0 + 1.0),
                          0.5 * std::sin(2 * M_PI * t / 20.0));
  const Eigen::Vector3d p(3.0 * t, 2.0 * std::sin(2 * M_PI * t / 25.0), 0.2 * std::sin(2 * M_PI * t / 6.0));
  return test::make_pose(p, w);
}

// Streams motions from t0 to t1 into `calibration` and solves once per second, as the service does.
class Stream {
 public:
  explicit Stream(unsigned seed) : rng_(seed) {}
  Eigen::Isometry3d X = test::example_T_camera_lidar();
  std::function<Eigen::Isometry3d(double)> path = lidar_pose_at;  // the lidar's, in its world
  double lidar_translation_scale =
      1.0;  // an odometry's scale error: biases what taxiing barely observes
  double rotation_noise_rad = 0.0003, translation_noise_m = 0.001;  // per odometry motion
  // Camera motions in [lost_from_s, lost_to_s) arrive as "lost" (not usable).
  double lost_from_s = -1.0, lost_to_s = -1.0;
  bool lidar_on = true;

  void run(OnlineHandEyeCalibration& c, double t0, double t1) {
    for (std::int64_t t = static_cast<std::int64_t>(t0 * kNsPerS); t < static_cast<std::int64_t>(t1 * kNsPerS);
         t += kCameraPeriodNs) {
      camera_motion(c, t, t + kCameraPeriodNs);
      if (lidar_on && (t + kCameraPeriodNs) % kLidarPeriodNs < kCameraPeriodNs) {
        const std::int64_t l1 = (t + kCameraPeriodNs) / kLidarPeriodNs * kLidarPeriodNs;
        lidar_motion(c, l1 - kLidarPeriodNs, l1);
      }
      if ((t + kCameraPeriodNs) % kNsPerS < kCameraPeriodNs) {
        if (const auto u = c.solve()) last = *u;
      }
    }
  }
  est::calib::OnlineHandEyeUpdate last;

 private:
  Eigen::Isometry3d noise() {
    auto g = [&](double s) { return Eigen::Vector3d(s * n_(rng_), s * n_(rng_), s * n_(rng_)); };
    return test::make_pose(g(translation_noise_m), g(rotation_noise_rad));
  }
  void camera_motion(OnlineHandEyeCalibration& c, std::int64_t a, std::int64_t b) {
    const double ta = static_cast<double>(a) / kNsPerS, tb = static_cast<double>(b) / kNsPerS;
    const Eigen::Isometry3d A = X * path(ta).inverse() * path(tb) * X.inverse();
    c.add_camera_motion(a, b, noise() * A, !(tb > lost_from_s && tb <= lost_to_s));
  }
  void lidar_motion(OnlineHandEyeCalibration& c, std::int64_t a, std::int64_t b) {
    const double ta = static_cast<double>(a) / kNsPerS, tb = static_cast<double>(b) / kNsPerS;
    Eigen::Isometry3d B = path(ta).inverse() * path(tb);
    B.translation() *= lidar_translation_scale;
    c.add_lidar_motion(a, b, noise() * B, true);
  }
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

Eigen::Isometry3d offset(const Eigen::Isometry3d& X, const Eigen::Vector3d& dt_m, const Eigen::Vector3d& dw_rad) {
  return est::calib::perturbed_extrinsic(X, (est::calib::Vector6() << dt_m, dw_rad).finished());
}

est::calib::Vector6 error_of(const OnlineHandEyeCalibration& c, const Eigen::Isometry3d& X) {
  return est::calib::extrinsic_difference(c.state().estimate.T_camera_lidar, X);
}

// With this noise 60 pairs determine the translation to about 1 cm (each pair's (R_A - I) t_X
// = R_X t_B - t_A sees a few mm of noise through a 0.1 rad lever) and the rotation to a few
// hundredths of a degree; noise-free the pipeline recovers X to 0.1 mm (measured). The bounds
// leave a factor of about 1.5 over the measured errors, and are well inside the start errors.
constexpr double kTranslationBoundM = 0.03;
constexpr double kRotationBoundRad = 0.0017;  // 0.1 degree

OnlineHandEyeConfig test_config() {
  OnlineHandEyeConfig cfg;
  // A 0.5 s pair chains 15 camera and 5 lidar motions of the noise above.
  cfg.hand_eye.rotation_sigma_rad = 0.0015;
  cfg.hand_eye.translation_sigma_m = 0.005;
  return cfg;
}

TEST(OnlineHandEye, ConvergesToTheTrueExtrinsicFromAStartOff) {
  Stream s(1);
  const Eigen::Isometry3d start = offset(s.X, {0.05, -0.04, 0.03}, {0.03, -0.02, 0.025});
  OnlineHandEyeCalibration c(start, test_config());
  s.run(c, 0.0, 60.0);
  const est::calib::Vector6 e = error_of(c, s.X);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), kTranslationBoundM) << e.transpose();
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad) << e.transpose();
  EXPECT_TRUE(s.last.hand_eye.ok()) << s.last.hand_eye.message;
  EXPECT_EQ(c.counters().chain_breaks, 0u);
  EXPECT_EQ(c.counters().history_dropped, 0u);
  EXPECT_GT(c.counters().solves, 30u);
  EXPECT_EQ(c.window_size(), test_config().window_pairs);
}

TEST(OnlineHandEye, FollowsAMountShift) {
  Stream s(2);
  OnlineHandEyeCalibration c(s.X, test_config());
  s.run(c, 0.0, 30.0);
  ASSERT_LT(error_of(c, s.X).head<3>().cwiseAbs().maxCoeff(), kTranslationBoundM);
  s.X = offset(s.X, {0.03, -0.03, 0.028}, {0.021, -0.017, 0.021});  // 5 cm, ~2 degrees
  // Measured with the default config (a 60-pair window, 30 s of pairs, covariances scaled for the
  // overlap): the newest 8 pairs (4 s) alone no longer fit the rest of the window 2 s after the
  // shift, and the change is confirmed by the next solve, 3 s after it (the window's solve alone
  // against the tracker confirmed it after 17 s: it moves only as new pairs replace old ones). The
  // window is then cut to those 8 pairs; the estimate is within 3 cm 9 s after the shift and
  // within 0.2 / 0.1 degrees after 14 / 22 s, as the window fills again. No second change.
  double detected_after_s = -1.0;
  for (int k = 30; k < 70; ++k) {
    s.run(c, k, k + 1);
    if (detected_after_s < 0.0 && c.state().changes_detected > 0) detected_after_s = k + 1 - 30.0;
  }
  const est::calib::Vector6 e = error_of(c, s.X);
  std::printf("mount shift detected after %.0f s, %lld change(s); then error t %.4f m, r %.3f deg\n", detected_after_s,
              static_cast<long long>(c.state().changes_detected), e.head<3>().cwiseAbs().maxCoeff(),
              e.tail<3>().cwiseAbs().maxCoeff() * 180.0 / M_PI);
  EXPECT_GT(detected_after_s, 0.0) << "no change detected";
  EXPECT_LE(detected_after_s, 5.0);
  EXPECT_EQ(c.state().changes_detected, 1);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), kTranslationBoundM) << e.transpose();
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad) << e.transpose();
}

// A commanded restart (DL_Reset, target calibration) goes back to the configured extrinsic with
// an empty window, and the calibration converges again from there.
TEST(OnlineHandEye, RestartGoesBackToTheInitialExtrinsicAndConvergesAgain) {
  Stream s(1);
  const Eigen::Isometry3d start = offset(s.X, {0.05, -0.04, 0.03}, {0.03, -0.02, 0.025});
  OnlineHandEyeCalibration c(start, test_config());
  s.run(c, 0.0, 60.0);
  ASSERT_LT(error_of(c, s.X).tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad);
  const std::uint64_t solves_before = c.counters().solves;
  c.restart();
  EXPECT_EQ(c.window_size(), 0u);
  EXPECT_TRUE(c.state().estimate.T_camera_lidar.isApprox(start, 1e-12));
  EXPECT_EQ(c.counters().solves, solves_before);  // the counters go on
  s.run(c, 60.0, 120.0);
  const est::calib::Vector6 e = error_of(c, s.X);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), kTranslationBoundM) << e.transpose();
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad) << e.transpose();
  EXPECT_EQ(c.counters().chain_breaks, 0u);
}

TEST(OnlineHandEye, ALostStretchBreaksTheChainWithoutSpoilingTheEstimate) {
  Stream s(3);
  s.lost_from_s = 10.0;
  s.lost_to_s = 12.0;
  OnlineHandEyeCalibration c(offset(s.X, {0.03, 0.0, 0.0}, {0.0, 0.02, 0.0}), test_config());
  s.run(c, 0.0, 60.0);
  EXPECT_GE(c.counters().chain_breaks, 1u);
  const est::calib::Vector6 e = error_of(c, s.X);
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), kTranslationBoundM) << e.transpose();
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad) << e.transpose();
}

TEST(OnlineHandEye, WithoutTheLidarNothingGrowsAndNothingIsSolved) {
  Stream s(4);
  s.lidar_on = false;
  OnlineHandEyeConfig cfg = test_config();
  cfg.history_capacity = 50;
  OnlineHandEyeCalibration c(s.X, cfg);
  s.run(c, 0.0, 10.0);  // 300 camera motions into a history of 50
  EXPECT_EQ(c.counters().solves, 0u);
  // The chain's start and one pose per motion went in; all but 50 were dropped.
  EXPECT_EQ(c.counters().history_dropped, c.counters().camera_motions + 1 - 50);
  EXPECT_GT(c.counters().camera_motions, 290u);
  EXPECT_EQ(c.window_size(), 0u);
}

// Taxiing: 2 m/s forward, yaw turns of +-5 degrees over 20 s, the airframe pitching by 0.5 degrees
// at 0.25 Hz; no roll. The translation is unobserved (the camera's centre, 5 m ahead of the
// lidar, moves with it but for the turns' small lever); the rotations are observed, about the
// camera's x and y through the translation (the camera travels along R_X t_B), about its optical
// axis through the pitching.
Eigen::Isometry3d taxiing_pose_at(double t) {
  const double yaw = 0.087 * std::sin(2 * M_PI * t / 20.0),
               pitch = 0.0087 * std::sin(2 * M_PI * t / 4.0);
  const Eigen::Vector3d p(2.0 * t, 1.7 * (1.0 - std::cos(2 * M_PI * t / 20.0)), 0.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

// The deck rig's shape: camera optical axis along lidar x, its centre 5 m ahead and 1.6 m below.
Eigen::Isometry3d deck_T_camera_lidar() {
  Eigen::Isometry3d X = test::example_T_camera_lidar();
  X.translation() = -X.linear() * Eigen::Vector3d(5.0, 0.0, -1.6);
  return X;
}

// X turned by dw (camera frame) about the camera's own centre: its position in the lidar frame,
// -R^T t, stays.
Eigen::Isometry3d turned_about_camera_centre(const Eigen::Isometry3d& X,
                                             const Eigen::Vector3d& dw_rad) {
  Eigen::Isometry3d T = X;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(dw_rad.norm(), dw_rad.normalized()).toRotationMatrix();
  T.linear() = R * X.linear();
  T.translation() = R * X.translation();
  return T;
}

// An installation error of 0.5 degrees about the camera's x and y, the camera's centre where it
// was configured, and a lidar odometry whose translations are 1 % long: taxiing finds the
// rotations and holds the unobserved centre. Without the hold, the scale error's pull along the
// weakly observed translation moves the centre by centimetres.
TEST(OnlineHandEye, TaxiingFindsTheRotationAndHoldsTheUnobservedCentre) {
  for (const bool hold : {true, false}) {
    Stream s(5);
    s.path = taxiing_pose_at;
    s.X = deck_T_camera_lidar();
    s.lidar_translation_scale = 1.01;
    const Eigen::Isometry3d start =
        turned_about_camera_centre(s.X, Eigen::Vector3d(0.0087, -0.0087, 0.0));
    OnlineHandEyeConfig cfg = test_config();
    if (!hold) cfg.unobserved_hold = {0.0, 0.0};
    OnlineHandEyeCalibration c(start, cfg);
    s.run(c, 0.0, 90.0);
    const est::calib::Vector6 e = error_of(c, s.X);
    const double centre_moved_m =
        (est::calib::camera_centre_in_lidar(c.state().estimate.T_camera_lidar) -
         est::calib::camera_centre_in_lidar(s.X))
            .norm();
    std::printf(
        "hold %d: rotation error %.3f / %.3f / %.3f deg, centre moved %.4f m, held %d translation "
        "/ %d rotation\n",
        hold, e[3] * 180 / M_PI, e[4] * 180 / M_PI, e[5] * 180 / M_PI, centre_moved_m,
        s.last.held.translation, s.last.held.rotation);
    if (hold) {
      EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), kRotationBoundRad) << e.transpose();
      EXPECT_LT(centre_moved_m, 0.002);  // measured 0.6 mm
      EXPECT_EQ(s.last.held.translation, 3);
      EXPECT_EQ(c.state().status, est::calib::ExtrinsicStatus::kUnobservableAxes);
    } else {
      EXPECT_GT(centre_moved_m, 0.02)
          << "the stream does not exercise the hold";  // measured 8.3 cm
    }
  }
}

}  // namespace
}  // namespace deckloc
