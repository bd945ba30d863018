// The fusion library on synthetic odometry streams with known truth (fusion_test_streams.hpp):
// accuracy against either odometry, exactness across marginalisation, the bounded window, the
// deck contact, the predicted pose and the lidar's scan-to-map precedence.
#include <algorithm>

#include <gtest/gtest.h>

#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

constexpr int kCamera = static_cast<int>(fu::Sensor::kCamera);
constexpr int kLidar = static_cast<int>(fu::Sensor::kLidar);

TEST(FusionEstimator, TwoConsistentNoisyOdometriesFuseToLowerErrorThanEither) {
  // Dead-reckoning error is a random walk: one run says little, so the mean squared error over
  // several seeds is compared. The two odometries are equally noisy per node interval (the camera
  // makes three frames per scan), so fusing them should halve the mean squared error; it must at
  // least beat the better one by 25 %.
  double vo_mse = 0, lo_mse = 0, fused_mse = 0;
  constexpr unsigned kSeeds = 6;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    StreamOptions o;
    o.seed = seed;
    o.duration_s = 10.0;
    o.visual.sigma_translation_m = o.lidar.sigma_translation_m / std::sqrt(3.0);
    o.visual.sigma_rotation_rad = o.lidar.sigma_rotation_rad / std::sqrt(3.0);
    const std::vector<StreamEvent> events = make_streams(o);
    fu::FusionEstimator f = make_estimator();
    const std::vector<fu::FusedPose> fused = run_fusion(f, events);
    ASSERT_GT(fused.size(), 95u);
    const DeadReckoning vo = dead_reckon(events, fu::MeasurementKind::kVisualFrame, camera_mount());
    const DeadReckoning lo = dead_reckon(events, fu::MeasurementKind::kLidarScan, lidar_mount());
    vo_mse += std::pow(position_rmse(vo.stamps, vo.poses), 2) / kSeeds;
    lo_mse += std::pow(position_rmse(lo.stamps, lo.poses), 2) / kSeeds;
    fused_mse += std::pow(fused_rmse(fused), 2) / kSeeds;
    for (std::size_t i = 0; i < fused.size(); ++i) {
      EXPECT_FALSE(fused[i].coasted);
      // Nothing failed: after the first intervals both sensors are used all the time.
      if (i < 8) continue;
      EXPECT_EQ(fused[i].sensors[kCamera].verdict, fu::SensorVerdict::kUsed) << "seed " << seed << " node " << i;
      EXPECT_EQ(fused[i].sensors[kLidar].verdict, fu::SensorVerdict::kUsed) << "seed " << seed << " node " << i;
    }
  }
  EXPECT_LT(fused_mse, 0.75 * std::min(vo_mse, lo_mse)) << "vo " << vo_mse << ", lo " << lo_mse << ", fused " << fused_mse;
}

TEST(FusionEstimator, OdometriesWithWhiteNoiseAroundADriftFuseOverAMinuteToLowerErrorThanEither) {
  // The simulator's odometries err like this: white noise around a trajectory that drifts (the
  // camera's white noise is small, the lidar's large), and over a minute the drift dominates.
  // Under an error model that describes them, the two drift alike per node interval; fused, the
  // mean squared error over the seeds must beat the better one by 25 %. (Under the service's
  // error models, which think the lidar drifts four times faster than it does here, fused was
  // 0.049 m² against the lidar's 0.030 m².)
  double vo_mse = 0, lo_mse = 0, fused_mse = 0;
  constexpr unsigned kSeeds = 3;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    StreamOptions o;
    o.seed = seed;
    o.duration_s = 60.0;
    o.lidar.sigma_translation_m = 0.003;
    o.lidar.sigma_rotation_rad = 0.0002;
    o.visual.sigma_translation_m = o.lidar.sigma_translation_m / std::sqrt(3.0);
    o.visual.sigma_rotation_rad = o.lidar.sigma_rotation_rad / std::sqrt(3.0);
    o.visual.white_translation_m = 0.005;
    o.visual.white_rotation_rad = 0.0003;
    o.lidar.white_translation_m = 0.015;
    o.lidar.white_rotation_rad = 0.002;
    const std::vector<StreamEvent> events = make_streams(o);
    fu::FusionConfig config;
    config.deck_contact.enabled = false;  // the rig's truth rolls and pitches by up to 0.6 degrees
    for (fu::OdometryErrorConfig* e : {&config.visual_error, &config.lidar_error}) {
      e->drift_translation_m_per_sqrt_s = 1e-4;  // the reported covariances are the whole walk
      e->drift_rotation_rad_per_sqrt_s = 1e-6;
      e->reported_walk_scale = 1.0;  // the streams' interval errors are independent
    }
    config.visual_error.pose_sigma_translation_m = 0.006;  // with the camera's 7 m lever arm
    config.visual_error.pose_sigma_rotation_rad = 0.0003;
    config.lidar_error.pose_sigma_translation_m = 0.016;
    config.lidar_error.pose_sigma_rotation_rad = 0.002;
    fu::FusionEstimator f = make_estimator(config);
    const std::vector<fu::FusedPose> fused = run_fusion(f, events);
    ASSERT_GT(fused.size(), 590u);
    const DeadReckoning vo = dead_reckon(events, fu::MeasurementKind::kVisualFrame, camera_mount());
    const DeadReckoning lo = dead_reckon(events, fu::MeasurementKind::kLidarScan, lidar_mount());
    const double vo_rmse = position_rmse(vo.stamps, vo.poses), lo_rmse = position_rmse(lo.stamps, lo.poses);
    vo_mse += vo_rmse * vo_rmse / kSeeds;
    lo_mse += lo_rmse * lo_rmse / kSeeds;
    fused_mse += std::pow(fused_rmse(fused), 2) / kSeeds;
    // The chi-square gates are at 99.9 %: over 600 intervals a false alarm or two of each (the
    // interval's and the window's) may leave a sensor out (each for the re-admission hysteresis);
    // more would say the error model is off. (Seeds 1-3: 2, 2, 2 of the interval's gate, 1, 2, 0
    // of the window's.)
    int exclusions = 0;
    for (std::size_t i = 8; i < fused.size(); ++i) {
      for (const int s : {kCamera, kLidar}) {
        exclusions += fused[i].sensors[s].verdict != fu::SensorVerdict::kUsed &&
                      fused[i - 1].sensors[s].verdict == fu::SensorVerdict::kUsed;
      }
    }
    EXPECT_LE(exclusions, 4) << "seed " << seed;
  }
  EXPECT_LT(fused_mse, 0.75 * std::min(vo_mse, lo_mse)) << "vo " << vo_mse << ", lo " << lo_mse << ", fused " << fused_mse;
}

TEST(FusionEstimator, FusedCovarianceIsBoundedByTheOdometriesNoise) {
  StreamOptions o;
  o.duration_s = 10.0;
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_fusion(f, make_streams(o));
  ASSERT_FALSE(fused.empty());
  // The position variance grows with the distance travelled from the first node but stays
  // positive and finite, and it grows: the past is marginalised, not forgotten.
  const double early = fused[30].covariance.topLeftCorner<3, 3>().trace();
  const double late = fused.back().covariance.topLeftCorner<3, 3>().trace();
  EXPECT_GT(early, 0.0);
  EXPECT_GT(late, early);
  EXPECT_LT(late, 1.0);
}

TEST(FusionEstimator, WindowNeverGrows) {
  StreamOptions o;
  o.duration_s = 60.0;
  fu::FusionConfig config = stream_fusion_config();
  config.window_nodes = 12;
  fu::FusionEstimator f = make_estimator(config);
  const std::size_t factor_capacity = f.graph().factor_capacity();
  std::size_t nodes = 0;
  for (const StreamEvent& e : make_streams(o)) {
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) ++nodes;
    ASSERT_LE(f.graph().size(), 12u);
    ASSERT_EQ(f.graph().capacity(), 12u);
    ASSERT_LE(f.graph().factor_count(), factor_capacity);
    ASSERT_EQ(f.graph().factor_capacity(), factor_capacity);
  }
  EXPECT_EQ(nodes, 599u);
  EXPECT_EQ(f.graph().size(), 12u);
  EXPECT_EQ(f.counters().factors_outside_window, 0u);
}

TEST(FusionEstimator, ExactOdometriesAreReproducedAcrossMarginalisation) {
  // Motions without error, under the service's error models (white pose noise and drifting
  // frames): every factor is satisfied by the truth, so the fused path must stay on it however
  // often the window marginalises and the frames' priors are loosened. Once the camera alone,
  // once both sensors.
  for (const bool with_lidar : {false, true}) {
    StreamOptions o;
    o.duration_s = 25.0;
    o.camera_offset_s = 0.0;  // the first frame at the initial pose's stamp: no gap to bridge
    o.visual.sigma_translation_m = o.lidar.sigma_translation_m = 1e-7;
    o.visual.sigma_rotation_rad = o.lidar.sigma_rotation_rad = 1e-8;
    std::vector<StreamEvent> events = make_streams(o);
    if (!with_lidar) {
      events.erase(std::remove_if(events.begin(), events.end(),
                                  [](const StreamEvent& e) { return e.m.kind == fu::MeasurementKind::kLidarScan; }),
                   events.end());
    }
    fu::FusionConfig config;
    config.deck_contact.enabled = false;  // the rig's truth rolls and pitches by up to 0.6 degrees
    fu::FusionEstimator f(config, truth_at(0.0), true, with_lidar);
    f.set_extrinsics(camera_mount(), lidar_mount());
    const std::vector<fu::FusedPose> fused = run_fusion(f, events);
    ASSERT_GT(fused.size(), 240u);
    EXPECT_LT(fused_max_error(fused), 1e-4) << (with_lidar ? "camera and lidar" : "camera alone");
  }
}

TEST(FusionEstimator, ALoneNoisyOdometryIsReproducedExactly) {
  // With one sensor every node is that sensor's trajectory through its frame, and nothing else
  // may move the frame: the fused path must be the odometry's own, noise and all, however the
  // window marginalises.
  StreamOptions o;
  o.duration_s = 25.0;
  o.camera_offset_s = 0.0;
  o.visual.sigma_translation_m = 0.004;
  std::vector<StreamEvent> events = make_streams(o);
  events.erase(std::remove_if(events.begin(), events.end(),
                              [](const StreamEvent& e) { return e.m.kind == fu::MeasurementKind::kLidarScan; }),
               events.end());
  fu::FusionConfig config;
  config.deck_contact.enabled = false;  // nothing but the odometry may place the nodes here
  fu::FusionEstimator f(config, truth_at(0.0), true, false);
  f.set_extrinsics(camera_mount(), lidar_mount());
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  const DeadReckoning vo = dead_reckon(events, fu::MeasurementKind::kVisualFrame, camera_mount());
  double worst = 0;
  std::size_t j = 0;
  for (const fu::FusedPose& p : fused) {
    while (j < vo.stamps.size() && vo.stamps[j] < p.stamp_s - 1e-6) ++j;
    if (j == vo.stamps.size()) break;
    worst = std::max(worst, (p.T_deck_body.translation() - vo.poses[j].translation()).norm());
  }
  EXPECT_LT(worst, 1e-4) << fused_rmse(fused) << " vo " << position_rmse(vo.stamps, vo.poses);
}

TEST(FusionEstimator, DeckContactHoldsTheHeightThatNoOdometryObserves) {
  // Both odometries' rotations err by a steady 0.2 mrad of pitch per interval (a bias no gate
  // sees: they agree). Dead-reckoned, the pitch grows by 0.1 degrees a second and, over the
  // distance taxied, the height walks off; the deck contact keeps it within its sigma.
  StreamOptions o;
  o.duration_s = 30.0;
  o.camera_offset_s = 0.0;
  o.visual.sigma_translation_m = o.lidar.sigma_translation_m = 1e-6;
  o.visual.sigma_rotation_rad = o.lidar.sigma_rotation_rad = 1e-7;
  std::vector<StreamEvent> events = make_streams(o);
  for (StreamEvent& e : events) {
    const bool camera = e.m.kind == fu::MeasurementKind::kVisualFrame;
    const Eigen::Isometry3d mount = camera ? camera_mount() : lidar_mount();
    const double share = camera ? 1.0 / 3.0 : 1.0;  // three frames per interval
    const Eigen::Isometry3d bias(Eigen::AngleAxisd(share * 2e-4, Eigen::Vector3d::UnitY()));
    e.m.motion = e.m.motion * (mount.inverse() * bias * mount);
  }
  double worst_height[2] = {0, 0};
  for (const bool contact : {false, true}) {
    fu::FusionConfig config;
    config.deck_contact.enabled = contact;
    fu::FusionEstimator f = make_estimator(config);
    for (const fu::FusedPose& p : run_fusion(f, events)) {
      worst_height[contact] = std::max(worst_height[contact], std::abs(p.T_deck_body.translation().z()));
    }
  }
  EXPECT_GT(worst_height[0], 0.5) << "the bias must show without the deck contact";
  EXPECT_LT(worst_height[1], 0.05);
}

TEST(FusionEstimator, PredictedPoseCarriesTheLatestNodeForwardWithTheVisualIncrements) {
  StreamOptions o;
  o.duration_s = 5.0;
  fu::FusionEstimator f = make_estimator();
  const std::vector<StreamEvent> events = make_streams(o);
  std::size_t checked = 0;
  fu::FusedPose latest;
  for (const StreamEvent& e : events) {
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) latest = p;
    const std::optional<fu::FusedPose> ahead = f.predicted();
    if (!ahead || e.m.kind != fu::MeasurementKind::kVisualFrame) continue;
    EXPECT_NEAR(ahead->stamp_s, e.m.to_s, 1e-9);
    // Up to 0.1 s ahead of the latest node: the prediction adds at most a centimetre of error to
    // the node's, and its covariance grows over the node's.
    const fu::FusedPose& node = f.graph().empty() ? *ahead : latest;
    const double node_error = (node.T_deck_body.translation() - truth_at(node.stamp_s).translation()).norm();
    EXPECT_LT((ahead->T_deck_body.translation() - truth_at(ahead->stamp_s).translation()).norm(), node_error + 0.01);
    EXPECT_GE(ahead->covariance.trace(), node.covariance.trace());
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST(FusionEstimator, ScanToMapMotionSupersedesTheScanToScanMotionOfTheSameInterval) {
  StreamOptions o;
  o.duration_s = 10.0;
  std::vector<StreamEvent> events;
  for (const StreamEvent& e : make_streams(o)) {
    if (e.m.kind != fu::MeasurementKind::kLidarScan) {
      events.push_back(e);
      continue;
    }
    // As the lidar odometry task sends them: the refined (scan-to-map) motion first, then a
    // scan-to-scan motion that is 0.2 m off.
    StreamEvent map = e;
    map.m.kind = fu::MeasurementKind::kLidarMap;
    events.push_back(map);
    StreamEvent scan = e;
    Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
    off.translation().y() = 0.2;
    scan.m.motion = scan.m.motion * off;
    events.push_back(scan);
  }
  fu::FusionConfig config = stream_fusion_config();
  config.use_lidar_map_factors = true;
  fu::FusionEstimator f = make_estimator(config);
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  ASSERT_GT(fused.size(), 95u);
  for (std::size_t i = 8; i < fused.size(); ++i) {
    EXPECT_EQ(fused[i].sensors[kLidar].verdict, fu::SensorVerdict::kUsed) << fused[i].stamp_s;
  }
  EXPECT_LT(fused_max_error(fused), 0.05);
}

}  // namespace
}  // namespace deckloc::test
