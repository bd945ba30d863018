// The CAN publisher's pose group against a recording bus: which frames go out for a pose of the
// configured stream, what they decode to (position, attitude, velocity, the pose's quality), the
// rate limit and saturation; and the yaw-pitch-roll of DL_PoseAttitude.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "can_publisher_test_support.hpp"
#include "firmware_app/can/pose_angles.hpp"

namespace deckloc::app::can {
namespace {

using namespace test;

TEST(CanPublisher, APoseOfTheStreamSendsThePoseGroupThatDecodesToIt) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  pub.on_pose(pose_at(12.3456, 101.2345, -7.891, 30.0, TrajectoryStream::kVisual));  // other stream
  EXPECT_TRUE(bus.sent.empty());
  pub.on_pose(pose_at(12.3, 100.0, -7.9, 29.0));
  pub.on_pose(pose_at(12.4, 100.5, -7.8, 31.0));
  ASSERT_EQ(bus.sent.size(), 10u);  // two groups of five messages
  const auto time = decoded_with_id(bus, MessageId::kPoseTime);
  const auto pos = decoded_with_id(bus, MessageId::kPosePosition);
  const auto att = decoded_with_id(bus, MessageId::kPoseAttitude);
  const auto vel = decoded_with_id(bus, MessageId::kVelocity);
  ASSERT_EQ(time.size(), 2u);
  EXPECT_EQ(time[1].values[pose_time::kPoseStamp], 12400.0);
  EXPECT_EQ(time[1].values[pose_time::kPoseSource], 1.0);  // lidar
  EXPECT_NEAR(pos[1].values[pose_position::kX], 100.5, 0.0005);
  EXPECT_NEAR(pos[1].values[pose_position::kY], -7.8, 0.0005);
  EXPECT_NEAR(pos[1].values[pose_position::kZ], 0.25, 0.005);
  EXPECT_NEAR(att[1].values[pose_attitude::kYaw], 31.0, 0.005);
  // The three messages of one pose carry one counter value.
  EXPECT_EQ(time[1].counter, pos[1].counter);
  EXPECT_EQ(time[1].counter, att[1].counter);
  EXPECT_EQ(vel[0].values[velocity::kValid], 0.0);  // no previous pose
  EXPECT_NEAR(vel[1].values[velocity::kVelX], 5.0, 0.001);
  EXPECT_NEAR(vel[1].values[velocity::kVelY], 1.0, 0.001);
  EXPECT_NEAR(vel[1].values[velocity::kYawRate], 20.0, 0.01);
  EXPECT_EQ(pub.stats().poses_published, 2u);
  EXPECT_EQ(pub.stats().saturated_signals, 0u);
}

TEST(CanPublisher, PoseQualityCarriesTheFusedSigmasAndTheSensorsUsed) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.pose_stream = CanPoseStream::kFused;
  cfg.pose_rate_hz = 100.0;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  pub.on_pose(fused_at(1.0, 0.0144, 0.0009, 0.4, true, true));   // 12 cm, 3 cm, 0.4 deg
  pub.on_pose(fused_at(1.1, 0.0225, 0.0016, 0.5, false, true));  // the camera left out
  pub.on_pose(fused_at(1.2, 9.0, 16.0, 20.0, false, false));     // coasted, sigmas past the signals
  const auto q = decoded_with_id(bus, MessageId::kPoseQuality);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_NEAR(q[0].values[pose_quality::kStdX], 0.12, 0.005);
  EXPECT_NEAR(q[0].values[pose_quality::kStdY], 0.03, 0.005);
  EXPECT_NEAR(q[0].values[pose_quality::kStdYaw], 0.4, 0.025);
  EXPECT_EQ(q[0].values[pose_quality::kFusionState], 1.0);  // fused
  EXPECT_EQ(q[0].values[pose_quality::kCameraUsed], 1.0);
  EXPECT_EQ(q[0].values[pose_quality::kLidarUsed], 1.0);
  EXPECT_NEAR(q[1].values[pose_quality::kStdX], 0.15, 0.005);
  EXPECT_EQ(q[1].values[pose_quality::kFusionState], 2.0);  // degraded: the rig's camera left out
  EXPECT_EQ(q[1].values[pose_quality::kCameraUsed], 0.0);
  EXPECT_EQ(q[1].values[pose_quality::kLidarUsed], 1.0);
  // One step below "not available" (2.55 m, 12.75 deg), and counted in the heartbeat.
  EXPECT_NEAR(q[2].values[pose_quality::kStdX], 2.54, 1e-9);
  EXPECT_NEAR(q[2].values[pose_quality::kStdY], 2.54, 1e-9);
  EXPECT_NEAR(q[2].values[pose_quality::kStdYaw], 12.70, 1e-9);
  EXPECT_EQ(q[2].values[pose_quality::kFusionState], 2.0);
  EXPECT_EQ(pub.stats().saturated_signals, 3u);

  // A rig without a camera: the lidar alone is all it has.
  RecordingBus lidar_bus;
  CanPublisher lidar_rig(cfg, {false, true, true, false, true}, lidar_bus);
  lidar_rig.on_pose(fused_at(1.0, 0.0144, 0.0009, 0.4, false, true));
  EXPECT_EQ(
      decoded_with_id(lidar_bus, MessageId::kPoseQuality).at(0).values[pose_quality::kFusionState],
      3.0);
}

TEST(CanPublisher, ThePredictedStreamSaysSoAndCarriesItsQuality) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.pose_stream = CanPoseStream::kPredicted;
  cfg.pose_rate_hz = 50.0;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  TrajectorySample fused = fused_at(1.0, 0.0144, 0.0009, 0.4, true, true);
  pub.on_pose(fused);  // not the predicted stream
  EXPECT_TRUE(bus.sent.empty());
  for (int i = 0; i < 3; ++i) {
    TrajectorySample p = fused_at(1.0 + 0.02 * i, 0.0144, 0.0009, 0.4, true, true);
    p.stream = TrajectoryStream::kPredicted;
    pub.on_pose(p);
  }
  const auto time = decoded_with_id(bus, MessageId::kPoseTime);
  const auto q = decoded_with_id(bus, MessageId::kPoseQuality);
  ASSERT_EQ(time.size(), 3u);                              // 50 Hz
  EXPECT_EQ(time[0].values[pose_time::kPoseSource], 3.0);  // predicted
  EXPECT_NEAR(q[2].values[pose_quality::kStdX], 0.12, 0.005);
  EXPECT_EQ(q[2].values[pose_quality::kFusionState], 1.0);
}

TEST(CanPublisher, PoseQualityOfAnOdometryStreamSaysNotAvailable) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  pub.on_pose(pose_at(1.0, 1, 0, 0));
  const auto q = decoded_with_id(bus, MessageId::kPoseQuality);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NEAR(q[0].values[pose_quality::kStdX], 2.55, 1e-9);  // raw 255
  EXPECT_NEAR(q[0].values[pose_quality::kStdYaw], 12.75, 1e-9);
  EXPECT_EQ(q[0].values[pose_quality::kFusionState], 3.0);  // single sensor
  EXPECT_EQ(q[0].values[pose_quality::kLidarUsed], 1.0);
  EXPECT_EQ(q[0].values[pose_quality::kCameraUsed], 0.0);
  EXPECT_EQ(pub.stats().saturated_signals, 0u);
}

TEST(CanPublisher, PosesAboveTheConfiguredRateAreNotSent) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.pose_rate_hz = 5;  // every 200 ms; poses come every 100 ms
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  for (int i = 0; i < 10; ++i) pub.on_pose(pose_at(0.1 * i, i, 0, 0));
  EXPECT_EQ(pub.stats().poses_published, 5u);
  EXPECT_EQ(pub.stats().poses_rate_limited, 5u);
}

TEST(CanPublisher, OutOfRangePositionIsSaturatedAndCountedInTheHeartbeat) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  pub.on_pose(pose_at(1.0, 900.0, 0, 0));
  EXPECT_EQ(pub.stats().saturated_signals, 1u);
  NoFigures figures;
  pub.tick(from_seconds(1.0), figures);
  const auto hb = decoded_with_id(bus, MessageId::kHeartbeat);
  ASSERT_EQ(hb.size(), 1u);
  EXPECT_EQ(hb[0].values[heartbeat::kSaturatedSignals], 1.0);
}

TEST(CanPoseAngles, YawPitchRollOfAKnownRotation) {
  // R = Rz(0.3) Ry(-0.2) Rx(0.1) as a quaternion (z, then y, then x factors multiplied).
  const double y = 0.3, p = -0.2, r = 0.1;
  const double cy = std::cos(y / 2), sy = std::sin(y / 2), cp = std::cos(p / 2),
               sp = std::sin(p / 2), cr = std::cos(r / 2), sr = std::sin(r / 2);
  const std::array<double, 4> q = {cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
                                   sy * cp * cr - cy * sp * sr, cy * cp * cr + sy * sp * sr};
  const YawPitchRoll a = yaw_pitch_roll(q);
  EXPECT_NEAR(a.yaw, y, 1e-12);
  EXPECT_NEAR(a.pitch, p, 1e-12);
  EXPECT_NEAR(a.roll, r, 1e-12);
  EXPECT_NEAR(angle_difference(-3.1, 3.1), 2 * M_PI - 6.2, 1e-12);
}

}  // namespace
}  // namespace deckloc::app::can
