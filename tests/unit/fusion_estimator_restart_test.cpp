// Restarting fusion (the CAN commands DL_SetInitialPose and DL_Reset) on synthetic streams
// (fusion_test_streams.hpp).
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

constexpr int kCamera = static_cast<int>(fu::Sensor::kCamera);
constexpr int kLidar = static_cast<int>(fu::Sensor::kLidar);

// 20 s of exact odometries (as in ExactOdometriesAreReproducedAcrossMarginalisation), the camera's
// frames on the lidar's stamps.
std::vector<StreamEvent> exact_streams() {
  StreamOptions o;
  o.duration_s = 20.0;
  o.camera_offset_s = 0.0;
  o.visual.sigma_translation_m = o.lidar.sigma_translation_m = 1e-7;
  o.visual.sigma_rotation_rad = o.lidar.sigma_rotation_rad = 1e-8;
  return make_streams(o);
}

// The configuration for exact streams on the rig, whose truth rolls and pitches.
fu::FusionConfig no_deck_contact() {
  fu::FusionConfig config;
  config.deck_contact.enabled = false;
  return config;
}

// Exact odometries into an estimator that starts `start_offset` away from the truth; at `restart_s` (a lidar stamp) `restart_pose(f)` gives the pose to restart at.
// Returns the fused poses before and after the restart.
template <typename RestartPose>
std::pair<std::vector<fu::FusedPose>, std::vector<fu::FusedPose>> run_with_restart(
    const Eigen::Isometry3d& start_offset, double restart_s, RestartPose restart_pose) {
  fu::FusionEstimator f = make_estimator(no_deck_contact(), start_offset * truth_at(0.0));
  std::pair<std::vector<fu::FusedPose>, std::vector<fu::FusedPose>> out;
  bool restarted = false;
  for (const StreamEvent& e : exact_streams()) {
    if (!restarted && e.stamp_s > restart_s + 1e-9) {
      f.restart_at(restart_pose(f));
      restarted = true;
    }
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) (restarted ? out.second : out.first).push_back(p);
  }
  EXPECT_EQ(f.counters().restarts, 1u);
  return out;
}

TEST(FusionEstimator, RestartAtTheDeckHandlersPoseMovesTheTrajectoryThere) {
  // The fusion starts 6 m and 10 degrees off (the configured spot was wrong); the deck handler's
  // pose at 8 s (CAN DL_SetInitialPose) must put every later node on the truth, with no node
  // published twice or out of order.
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.translation() = Eigen::Vector3d(5.0, -3.0, 0.0);
  offset.linear() = est::rotation_from_rpy(0, 0, 10.0 * M_PI / 180.0);
  const auto [before, after] = run_with_restart(offset, 8.0, [](const fu::FusionEstimator& f) {
    return truth_at(f.latest_node_stamp_s().value());
  });
  ASSERT_GT(before.size(), 70u);
  ASSERT_GT(after.size(), 110u);
  EXPECT_GT(fused_max_error(before), 5.0);  // it was off before the command
  EXPECT_LT(fused_max_error(after), 1e-4);
  EXPECT_GT(after.front().stamp_s, before.back().stamp_s);
  EXPECT_LT(after.front().stamp_s, before.back().stamp_s + 0.15);  // at most the pending node lost
  for (std::size_t i = 1; i < after.size(); ++i) EXPECT_GT(after[i].stamp_s, after[i - 1].stamp_s);
  for (const fu::FusedPose& p : after) {
    EXPECT_EQ(p.sensors[kCamera].verdict, fu::SensorVerdict::kUsed);
    EXPECT_EQ(p.sensors[kLidar].verdict, fu::SensorVerdict::kUsed);
  }
}

TEST(FusionEstimator, ResetAtTheLatestPoseContinuesTheTrajectoryWithoutAJump) {
  // A reset (CAN DL_Reset, fusion) restarts the window at the latest fused pose: started on the
  // truth, with exact odometries, the path must stay on it through the restart.
  const auto [before, after] = run_with_restart(Eigen::Isometry3d::Identity(), 8.0,
                                                [](const fu::FusionEstimator& f) { return f.latest_pose(); });
  ASSERT_GT(after.size(), 110u);
  EXPECT_LT(fused_max_error(before), 1e-4);
  EXPECT_LT(fused_max_error(after), 1e-4);
}

// A pause (CAN DL_ModeRequest standby) from 8 s to 12 s: no measurement comes, the aircraft moves
// on. After the pause the first lidar motion starts the window at the pose given for its start
// (here the truth, as the deck handler would give it); nothing is coasted across the pause.
std::vector<fu::FusedPose> run_with_pause(bool fresh_start) {
  fu::FusionEstimator f = make_estimator(no_deck_contact());
  constexpr double kPauseFrom = 8.0, kPauseTo = 12.0;
  std::vector<fu::FusedPose> out;
  bool resumed = false;
  for (const StreamEvent& e : exact_streams()) {
    // The odometries restart after the pause too: no motion reaches back into it.
    if (e.m.from_s < kPauseTo - 1e-9 && e.stamp_s > kPauseFrom + 1e-9) continue;
    if (!resumed && e.stamp_s > kPauseTo) {
      resumed = true;
      if (fresh_start) {
        f.restart_after_pause(truth_at(kPauseTo));
      } else {
        f.restart_at(truth_at(kPauseTo));
      }
    }
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) out.push_back(p);
  }
  return out;
}

TEST(FusionEstimator, AfterAPauseTheWindowStartsAgainAtTheFirstMotion) {
  const std::vector<fu::FusedPose> all = run_with_pause(true);
  std::vector<fu::FusedPose> after;
  std::size_t in_pause = 0;
  for (const fu::FusedPose& p : all) {
    if (p.stamp_s > 8.05 && p.stamp_s < 12.05) ++in_pause;
    if (p.stamp_s > 12.05) after.push_back(p);
  }
  EXPECT_EQ(in_pause, 0u) << "no node across the pause";
  ASSERT_GT(after.size(), 70u);
  EXPECT_LT(fused_max_error(after), 1e-4);
  for (const fu::FusedPose& p : after) EXPECT_FALSE(p.coasted);
  // Restarting at the latest node instead (a reset's restart) coasts across the pause.
  std::size_t coasted = 0;
  for (const fu::FusedPose& p : run_with_pause(false)) coasted += p.coasted ? 1 : 0;
  EXPECT_GT(coasted, 0u) << "the test should show what the fresh start avoids";
}

}  // namespace
}  // namespace deckloc::test
