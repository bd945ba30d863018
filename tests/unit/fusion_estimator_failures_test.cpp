// Fusion's failure handling on synthetic streams (fusion_test_streams.hpp): corrupted, degenerate,
// lost and silent sensors are left out by the gates and come back with hysteresis.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/fusion_test_streams.hpp"

namespace deckloc::test {
namespace {

constexpr int kCamera = static_cast<int>(fu::Sensor::kCamera);
constexpr int kLidar = static_cast<int>(fu::Sensor::kLidar);

TEST(FusionEstimator, CorruptedLidarIsExcludedByTheGatesAndReadmittedAfterHysteresis) {
  StreamOptions o;
  o.duration_s = 20.0;
  std::vector<StreamEvent> events = make_streams(o);
  // From 8 s to 10 s the lidar reports a motion 0.15 m per scan too far to the left (it
  // matched a moving object): its covariance still claims millimetres.
  for (StreamEvent& e : events) {
    if (e.m.kind != fu::MeasurementKind::kLidarScan || e.m.to_s < 8.0 || e.m.to_s > 10.0) continue;
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.translation().y() = 0.15;
    e.m.motion = e.m.motion * error;
  }
  fu::FusionConfig config = stream_fusion_config();
  fu::FusionEstimator reference = make_estimator(config);
  const double reference_max_error = fused_max_error(run_fusion(reference, make_streams(o)));
  fu::FusionEstimator f = make_estimator(config);
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  double max_error = 0;
  bool excluded = false, readmitted = false;
  for (const fu::FusedPose& p : fused) {
    max_error = std::max(max_error, (p.T_deck_body.translation() - truth_at(p.stamp_s).translation()).norm());
    if (p.stamp_s > 8.05 && p.stamp_s < 10.0) {
      EXPECT_FALSE(p.sensors[kLidar].admitted) << p.stamp_s;
      EXPECT_TRUE(p.sensors[kLidar].verdict == fu::SensorVerdict::kMotionModel ||
                  p.sensors[kLidar].verdict == fu::SensorVerdict::kDisagreement)
          << p.stamp_s << ": " << fu::to_string(p.sensors[kLidar].verdict);
      EXPECT_TRUE(p.sensors[kCamera].admitted);
      excluded = true;
    }
    // Hysteresis: the lidar passes again from 10.1 s but is held out for readmit_intervals.
    if (p.stamp_s > 10.15 && p.stamp_s < 10.05 + 0.1 * (config.readmit_intervals - 1)) {
      EXPECT_EQ(p.sensors[kLidar].verdict, fu::SensorVerdict::kRecovering) << p.stamp_s;
    }
    if (p.stamp_s > 10.1 + 0.1 * config.readmit_intervals + 0.05 && p.sensors[kLidar].admitted) readmitted = true;
  }
  EXPECT_TRUE(excluded);
  EXPECT_TRUE(readmitted);
  // The corruption adds 3 m over 2 s; left out, it costs at most 3 cm more than a clean run
  // (the lidar comes back on a new trajectory through the fused pose: what its old one knew of
  // the past is gone, and the two runs' random walks part by 2 cm over the next 8 s).
  EXPECT_LT(max_error, reference_max_error + 0.03) << "clean run " << reference_max_error;
}

TEST(FusionEstimator, CorruptedVisualOdometryIsExcludedWhenItDriftsSlowly) {
  StreamOptions o;
  o.duration_s = 20.0;
  std::vector<StreamEvent> events = make_streams(o);
  // A visual scale error that the motion model alone could not see: 2 cm per frame forward
  // (6 cm per node interval, 0.6 m/s too fast) from 5 s to 15 s.
  for (StreamEvent& e : events) {
    if (e.m.kind != fu::MeasurementKind::kVisualFrame || e.m.to_s < 5.0 || e.m.to_s > 15.0) continue;
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.translation().z() = 0.02;  // optical z is forward
    e.m.motion = e.m.motion * error;
  }
  fu::FusionEstimator reference = make_estimator();
  const double reference_max_error = fused_max_error(run_fusion(reference, make_streams(o)));
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  double max_error = 0;
  int visual_out = 0;
  for (const fu::FusedPose& p : fused) {
    max_error = std::max(max_error, (p.T_deck_body.translation() - truth_at(p.stamp_s).translation()).norm());
    if (p.stamp_s > 5.2 && p.stamp_s < 15.0) {
      EXPECT_FALSE(p.sensors[kCamera].admitted) << p.stamp_s;
      EXPECT_TRUE(p.sensors[kLidar].admitted) << p.stamp_s;
      ++visual_out;
    }
  }
  EXPECT_GT(visual_out, 90);
  // 6 m of error over the 10 s, left out: at most 3 cm more than a clean run (10 s on the lidar alone).
  EXPECT_LT(max_error, reference_max_error + 0.03) << "clean run " << reference_max_error;
}

TEST(FusionEstimator, DegenerateLidarLeavesOutOnlyItsDegenerateDirection) {
  StreamOptions o;
  o.duration_s = 20.0;
  std::vector<StreamEvent> events = make_streams(o);
  // The lidar slides along the deck (lidar x) by 3 mm per scan more than it moved, and says it is
  // degenerate along x: its cross-track and heading information must still be used.
  for (StreamEvent& e : events) {
    if (e.m.kind != fu::MeasurementKind::kLidarScan) continue;
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.translation().x() = 0.003;
    e.m.motion = e.m.motion * error;
    e.m.health = fu::OdometryHealth::kDegenerate;
    e.m.degenerate_direction << 1, 0, 0, 0, 0, 0;
  }
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  const DeadReckoning lo = dead_reckon(events, fu::MeasurementKind::kLidarScan, lidar_mount());
  const DeadReckoning vo = dead_reckon(events, fu::MeasurementKind::kVisualFrame, camera_mount());
  EXPECT_GT(position_rmse(lo.stamps, lo.poses), 0.3);  // the lidar alone drifts along the deck
  EXPECT_LT(fused_rmse(fused), position_rmse(vo.stamps, vo.poses));  // its other directions still help
  for (std::size_t i = 8; i < fused.size(); ++i) {
    EXPECT_EQ(fused[i].sensors[kLidar].verdict, fu::SensorVerdict::kUsedPartly) << i;
  }
}

// Without a camera, a lidar degenerate along x leaves that direction to a guess. When the lidar
// odometry's motion there is its IMU-aided prediction, that guess is the lidar's motion (the
// IMU saw the speed change along the weave); otherwise it is fusion's constant-velocity model.
TEST(FusionEstimator, ADegenerateLidarsInertialPredictionCarriesItsDegenerateDirectionWithoutACamera) {
  StreamOptions o;
  o.duration_s = 20.0;
  const auto fused_error = [&o](bool inertial) {
    std::vector<StreamEvent> events;
    for (StreamEvent e : make_streams(o)) {
      if (e.m.kind != fu::MeasurementKind::kLidarScan) continue;  // no camera on this rig
      e.m.health = fu::OdometryHealth::kDegenerate;
      e.m.degenerate_direction << 1, 0, 0, 0, 0, 0;
      e.m.degenerate_direction_inertial = inertial;
      events.push_back(e);
    }
    fu::FusionEstimator f(fu::FusionConfig{}, truth_at(0.0), false, true);
    f.set_extrinsics(camera_mount(), lidar_mount());
    const std::vector<fu::FusedPose> fused = run_fusion(f, events);
    EXPECT_GT(fused.size(), 190u);
    for (std::size_t i = 8; i < fused.size(); ++i) {
      EXPECT_EQ(fused[i].sensors[kLidar].verdict, fu::SensorVerdict::kUsedPartly) << i;
    }
    return fused_rmse(fused);
  };
  const double coasted = fused_error(false), inertial = fused_error(true);
  std::vector<StreamEvent> lidar_only;
  for (const StreamEvent& e : make_streams(o)) {
    if (e.m.kind == fu::MeasurementKind::kLidarScan) lidar_only.push_back(e);
  }
  const DeadReckoning lo = dead_reckon(lidar_only, fu::MeasurementKind::kLidarScan, lidar_mount());
  const double lidar = position_rmse(lo.stamps, lo.poses);
  RecordProperty("fused_coasted_m", std::to_string(coasted));
  RecordProperty("fused_inertial_m", std::to_string(inertial));
  RecordProperty("lidar_alone_m", std::to_string(lidar));
  EXPECT_LT(inertial, 1.5 * lidar + 0.01) << "lidar alone " << lidar;
  EXPECT_GT(coasted, 2.0 * inertial) << "inertial " << inertial << ", lidar alone " << lidar;
}

TEST(FusionEstimator, VisualTrackingLossLeavesTheLidarAloneAndTheCameraComesBackWithHysteresis) {
  StreamOptions o;
  o.duration_s = 12.0;
  std::vector<StreamEvent> in = make_streams(o), events;
  // Tracking lost from 4 s to 6 s: health reports only, then the first motion spans the gap.
  for (StreamEvent e : in) {
    if (e.m.kind == fu::MeasurementKind::kVisualFrame && e.m.to_s > 4.0 && e.m.to_s < 6.0) {
      e.m.has_motion = false;
      e.m.health = fu::OdometryHealth::kLost;
    } else if (e.m.kind == fu::MeasurementKind::kVisualFrame && e.m.from_s > 3.9 && e.m.from_s < 6.0) {
      e.m.from_s = 3.98;  // the motion since the last tracked frame
    }
    events.push_back(e);
  }
  fu::FusionConfig config = stream_fusion_config();
  fu::FusionEstimator f = make_estimator(config);
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  bool back = false;
  for (const fu::FusedPose& p : fused) {
    EXPECT_LT((p.T_deck_body.translation() - truth_at(p.stamp_s).translation()).norm(), 0.1) << p.stamp_s;
    EXPECT_FALSE(p.coasted) << p.stamp_s;
    if (p.stamp_s > 4.1 && p.stamp_s < 5.95) {
      EXPECT_FALSE(p.sensors[kCamera].admitted) << p.stamp_s;
      EXPECT_EQ(p.sensors[kCamera].verdict, fu::SensorVerdict::kOwnHealth) << p.stamp_s;
    }
    if (p.stamp_s > 6.1 && p.stamp_s < 6.0 + 0.1 * config.readmit_intervals) {
      EXPECT_FALSE(p.sensors[kCamera].admitted) << p.stamp_s;
    }
    if (p.stamp_s > 6.2 + 0.1 * config.readmit_intervals) back = back || p.sensors[kCamera].admitted;
  }
  EXPECT_TRUE(back);
  EXPECT_GE(f.counters().visual_spans_rejected, 1u);
}

TEST(FusionEstimator, LidarDropoutKeepsNodesAtTheScanPeriodFromTheVisualOdometry) {
  StreamOptions o;
  o.duration_s = 12.0;
  std::vector<StreamEvent> in = make_streams(o), events;
  for (const StreamEvent& e : in) {
    const bool dropped = e.m.kind == fu::MeasurementKind::kLidarScan && e.m.to_s > 3.0 && e.m.to_s < 7.0;
    if (!dropped) events.push_back(e);
  }
  fu::FusionEstimator f = make_estimator();
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  ASSERT_GT(fused.size(), 100u);
  for (std::size_t i = 1; i < fused.size(); ++i) {
    EXPECT_NEAR(fused[i].stamp_s - fused[i - 1].stamp_s, 0.1, 1e-6) << fused[i].stamp_s;
    EXPECT_LT((fused[i].T_deck_body.translation() - truth_at(fused[i].stamp_s).translation()).norm(), 0.1);
    if (fused[i].stamp_s > 3.05 && fused[i].stamp_s < 7.0) {
      EXPECT_EQ(fused[i].sensors[kLidar].verdict, fu::SensorVerdict::kNoData);
      EXPECT_TRUE(fused[i].sensors[kCamera].admitted);
    }
  }
}

// The lidar's scans stop for 1 s (3.0-4.0 s); the lidar odometry's first motion after the gap
// spans it, from its last sweep before. `camera_silent_from_s`: the camera's frames stop there for
// good (a camera that failed), or never when it is past the end.
std::vector<StreamEvent> streams_with_a_lidar_gap(double duration_s, bool with_camera, double camera_silent_from_s) {
  StreamOptions o;
  o.duration_s = duration_s;
  std::vector<StreamEvent> events;
  for (StreamEvent e : make_streams(o)) {
    if (e.m.kind == fu::MeasurementKind::kVisualFrame && (!with_camera || e.m.to_s > camera_silent_from_s)) continue;
    if (e.m.kind == fu::MeasurementKind::kLidarScan) {
      if (e.m.to_s > 3.0 + 1e-9 && e.m.to_s < 4.0 - 1e-9) continue;
      if (std::abs(e.m.to_s - 4.0) < 1e-9) {
        e.m.from_s = 3.0;
        e.m.motion = lidar_mount().inverse() * truth_at(3.0).inverse() * truth_at(4.0) * lidar_mount();
        e.m.covariance *= 10.0;
      }
    }
    events.push_back(e);
  }
  return events;
}

TEST(FusionEstimator, AGapInTheScansWithoutACameraIsCrossedByTheScanAfterIt) {
  // Before, the node after the gap waited for visual frames that a rig without a camera never
  // sends: no fused pose after 3.0 s.
  fu::FusionEstimator f(stream_fusion_config(), truth_at(0.0), false, true);
  f.set_extrinsics(camera_mount(), lidar_mount());
  const std::vector<fu::FusedPose> fused = run_fusion(f, streams_with_a_lidar_gap(8.0, false, 0.0));
  ASSERT_FALSE(fused.empty());
  EXPECT_NEAR(fused.back().stamp_s, 8.0, 1e-6);
  bool across = false;
  for (std::size_t i = 1; i < fused.size(); ++i) {
    const double step = fused[i].stamp_s - fused[i - 1].stamp_s;
    if (std::abs(fused[i].stamp_s - 4.0) < 1e-6) {
      across = true;
      EXPECT_NEAR(step, 1.0, 1e-6);  // one node, its motion over the gap
    } else {
      EXPECT_NEAR(step, 0.1, 1e-6) << fused[i].stamp_s;
    }
    EXPECT_TRUE(fused[i].sensors[kLidar].admitted) << fused[i].stamp_s;
    EXPECT_LT((fused[i].T_deck_body.translation() - truth_at(fused[i].stamp_s).translation()).norm(), 0.05)
        << fused[i].stamp_s;
  }
  EXPECT_TRUE(across);
  EXPECT_EQ(f.counters().pending_overflow, 0u);
}

TEST(FusionEstimator, AGapInTheScansWaitsForTheCameraButNotForOneThatWentSilent) {
  const auto nodes_between = [](const std::vector<fu::FusedPose>& fused, double t0, double t1) {
    return std::count_if(fused.begin(), fused.end(), [&](const fu::FusedPose& p) { return p.stamp_s > t0 && p.stamp_s < t1; });
  };
  // A camera that runs carries the nodes across the gap at the scan period, as in a dropout.
  fu::FusionEstimator running = make_estimator();
  const std::vector<fu::FusedPose> carried = run_fusion(running, streams_with_a_lidar_gap(8.0, true, 100.0));
  EXPECT_EQ(nodes_between(carried, 3.05, 3.95), 9);
  // One that stopped before the gap cannot: the scan after it is taken once the lidar is
  // visual_gap_wait_s past the node the gap leaves uncovered, and the scans go on as nodes, each
  // solved once the lidar is visual_wait_s past it.
  fu::FusionEstimator silent = make_estimator();
  const fu::FusionConfig& config = silent.config();
  const std::vector<fu::FusedPose> crossed = run_fusion(silent, streams_with_a_lidar_gap(8.0, true, 2.5));
  ASSERT_FALSE(crossed.empty());
  EXPECT_EQ(nodes_between(crossed, 3.05, 3.95), 0);
  EXPECT_EQ(nodes_between(crossed, 3.95, 4.05), 1);
  EXPECT_NEAR(crossed.back().stamp_s, std::floor((8.0 - config.visual_wait_s) * 10.0 + 1e-9) / 10.0, 1e-6);
  // Not by the pending nodes' overflow, which forces the oldest through whatever it waits for.
  EXPECT_EQ(silent.counters().pending_overflow, 0u);
  EXPECT_EQ(running.counters().pending_overflow, 0u);
  for (const fu::FusedPose& p : crossed) {
    EXPECT_LT((p.T_deck_body.translation() - truth_at(p.stamp_s).translation()).norm(), 0.05) << p.stamp_s;
  }
}

TEST(FusionEstimator, ALoneSensorThatFailsOnlyTheMotionModelIsStillUsedRatherThanCoasting) {
  StreamOptions o;
  o.duration_s = 10.0;
  std::vector<StreamEvent> events;
  for (StreamEvent e : make_streams(o)) {
    if (e.m.kind != fu::MeasurementKind::kLidarScan) continue;  // no camera on this rig
    if (std::abs(e.m.to_s - 5.0) < 1e-6) {
      Eigen::Isometry3d jerk = Eigen::Isometry3d::Identity();
      jerk.translation().x() = 0.5;  // a real jerk of the aircraft: 2 sigma of the motion model
      e.m.motion = e.m.motion * jerk;
    }
    events.push_back(e);
  }
  fu::FusionEstimator f(fu::FusionConfig{}, truth_at(0.0), false, true);
  f.set_extrinsics(camera_mount(), lidar_mount());
  const std::vector<fu::FusedPose> fused = run_fusion(f, events);
  ASSERT_GT(fused.size(), 95u);
  bool used_alone = false;
  for (const fu::FusedPose& p : fused) {
    EXPECT_FALSE(p.coasted) << p.stamp_s;
    if (std::abs(p.stamp_s - 5.0) < 1e-6) {
      EXPECT_EQ(p.sensors[kLidar].verdict, fu::SensorVerdict::kUsedAlone);
      used_alone = true;
    }
    // With no other sensor there is nothing to wait for: a passing lidar is back at once.
    if (p.stamp_s > 5.25) {
      EXPECT_TRUE(p.sensors[kLidar].admitted) << p.stamp_s;
    }
    EXPECT_EQ(p.sensors[kCamera].verdict, fu::SensorVerdict::kNoData);
  }
  EXPECT_TRUE(used_alone);
  EXPECT_EQ(f.counters().coasted_nodes, 0u);
}

}  // namespace
}  // namespace deckloc::test
