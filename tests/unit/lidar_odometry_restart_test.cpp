// A commanded restart of the lidar odometry (DL_Reset over CAN): the map goes; the pose, the
// tracked velocity and the motion across the restart do not.
#include <gtest/gtest.h>

#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr int kSweeps = 10;
constexpr int kRestartAfter = 4;  // restart once this many sweeps are in

const Eigen::Isometry3d kStart = test::pose_xyz_yaw(0, 0, 2.0, 0);

// 6 m/s and 10 degrees/s from kStart: a keyframe every 2 m, so a map of several keyframes by the
// restart.
test::PoseAt moving_rig() {
  return test::moving_pose(kStart, 0.0, Eigen::Vector3d(6.0, 0.5, 0), 10 * kDegToRad);
}

LidarOdometryConfig restart_test_config() {
  LidarOdometryConfig config;
  config.max_points = 40000;
  config.max_rings = 64;
  return config;
}

struct RestartRun {
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();  // T_map_lidar after the last sweep
  std::size_t keyframes_after_restart = 0;                   // the map right after the next sweep
  bool map_empty_at_restart = false;
  double restart_motion_error_m = 0;                         // the motion across the restart
  Eigen::Isometry3d restart_scan_motion = Eigen::Isometry3d::Identity();  // its scan-to-scan solve
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
};

RestartRun run(bool restart) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const test::PoseAt moving = moving_rig();
  const LidarOdometryConfig config = restart_test_config();
  LidarOdometry lo(config);
  RestartRun r;
  Eigen::Isometry3d before = Eigen::Isometry3d::Identity();
  for (int k = 0; k < kSweeps; ++k) {
    if (k == kRestartAfter && restart) {
      lo.restart();
      r.map_empty_at_restart = lo.map().empty();
    }
    const OdometryStep& step = lo.process(test::cast_sweep(scene, model, k * model.sweep_s, moving));
    if (k == kRestartAfter) {
      r.keyframes_after_restart = lo.map().keyframes();
      r.restart_scan_motion = step.scan_motion;
      const Eigen::Isometry3d truth_motion = moving((k - 1) * model.sweep_s).inverse() * moving(k * model.sweep_s);
      r.restart_motion_error_m = (truth_motion.inverse() * (before.inverse() * step.T_map_lidar)).translation().norm();
    }
    before = step.T_map_lidar;
    r.last = step.T_map_lidar;
  }
  r.truth = kStart.inverse() * moving((kSweeps - 1) * model.sweep_s);
  return r;
}

TEST(LidarOdometryRestart, DropsTheMapAndKeepsThePoseAndTheMotion) {
  const RestartRun plain = run(false), restarted = run(true);
  ASSERT_GT(plain.keyframes_after_restart, 1u) << "the scene should give a map of several keyframes";
  EXPECT_TRUE(restarted.map_empty_at_restart);
  // The new map holds the sweep before the restart (and this one if it moved far enough).
  EXPECT_LT(restarted.keyframes_after_restart, plain.keyframes_after_restart);
  // The sweep after the restart is registered against the one before: its motion is not lost.
  EXPECT_LT(restarted.restart_motion_error_m, 0.02);
  // ... with the motion prior it would have had: the velocity is the motion's, not the map's. The
  // same target, guess and prior give the same solve, to the bit. (On the deck, whose plane leaves
  // the along-deck motion to the paint, the sweep without its prior came out 9 cm long.)
  EXPECT_TRUE(restarted.restart_scan_motion.isApprox(plain.restart_scan_motion, 1e-12))
      << "translation after the restart " << restarted.restart_scan_motion.translation().transpose()
      << " m, without the restart " << plain.restart_scan_motion.translation().transpose() << " m";
  const double plain_error = (plain.truth.inverse() * plain.last).translation().norm();
  const double restarted_error = (restarted.truth.inverse() * restarted.last).translation().norm();
  EXPECT_LT(restarted_error, 0.05) << "without the restart: " << plain_error << " m";
}

// A pause (standby over CAN): the sweeps while it lasts are not processed, the aircraft moves on,
// and the odometry restarts from the next sweep. That sweep starts a new map at the pose before the
// pause, with no motion (none was measured), and the motion after it is tracked again.
TEST(LidarOdometryRestart, AfterAPauseTheNextSweepStartsAgainAtTheLatestPose) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const test::PoseAt moving = moving_rig();
  const LidarOdometryConfig config = restart_test_config();
  constexpr int kPauseFrom = 4, kResumeAt = 8;  // sweeps 4-7 pass unprocessed (2.4 m travelled)
  LidarOdometry lo(config);
  Eigen::Isometry3d before_pause = Eigen::Isometry3d::Identity(), at_resume = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  bool motion_at_resume = true;
  std::size_t keyframes_at_resume = 0;
  constexpr int kLastSweep = kSweeps + 3;
  for (int k = 0; k <= kLastSweep; ++k) {
    if (k >= kPauseFrom && k < kResumeAt) continue;
    if (k == kResumeAt) lo.restart(RestartFrom::kNextSweep);
    const OdometryStep& step = lo.process(test::cast_sweep(scene, model, k * model.sweep_s, moving));
    if (k == kPauseFrom - 1) before_pause = step.T_map_lidar;
    if (k == kResumeAt) {
      at_resume = step.T_map_lidar;
      motion_at_resume = step.has_motion;
      keyframes_at_resume = lo.map().keyframes();
    }
    last = step.T_map_lidar;
  }
  EXPECT_FALSE(motion_at_resume);
  EXPECT_EQ(keyframes_at_resume, 0u) << "the first sweep enters the map with the second's motion";
  EXPECT_TRUE(at_resume.isApprox(before_pause, 1e-12)) << "the new map starts at the pose before the pause";
  const Eigen::Isometry3d truth_since_resume =
      moving(kResumeAt * model.sweep_s).inverse() * moving(kLastSweep * model.sweep_s);
  EXPECT_LT((truth_since_resume.inverse() * (at_resume.inverse() * last)).translation().norm(), 0.05);
}

TEST(LidarOdometryRestart, BeforeTheFirstSweepChangesNothing) {
  const LidarOdometryConfig config = restart_test_config();
  LidarOdometry lo(config);
  lo.restart();
  const test::Scene scene = test::rich_scene();
  const OdometryStep& first = lo.process(test::cast_sweep(scene, test::LidarModel{}, 0.0,
                                                          test::static_pose(kStart)));
  EXPECT_FALSE(first.has_motion);
  EXPECT_TRUE(first.T_map_lidar.isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace deckloc::est::lo
