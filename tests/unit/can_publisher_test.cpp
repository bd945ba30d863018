// The CAN publisher against a recording bus: which frames go out for a pose, at what rate, what
// they decode to, the periodic status messages, received commands and bus failures.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware_app/can/can_publisher.hpp"
#include "firmware_app/can/pose_angles.hpp"

namespace deckloc::app::can {
namespace {

class RecordingBus final : public hal::CanBus {
 public:
  hal::CanStatus send(const hal::CanFrame& f) override {
    sent.push_back(f);
    return status;
  }
  hal::CanStatus receive(hal::CanFrame& f) override {
    if (inbox.empty()) return hal::CanStatus::kNoFrame;
    f = inbox.front();
    inbox.erase(inbox.begin());
    return hal::CanStatus::kOk;
  }
  const std::string& error() const override { return error_text; }
  std::uint64_t tx_dropped() const override { return dropped; }
  std::vector<hal::CanFrame> sent, inbox;
  hal::CanStatus status = hal::CanStatus::kOk;
  std::string error_text = "bus test error";
  std::uint64_t dropped = 0;
};

class NoFigures final : public ServiceFigures {
 public:
  std::size_t task_count() const override { return 6; }
  TaskFigures task(std::size_t i) const override { return {0.5 * static_cast<double>(i), 1.0, 2.0, i}; }
  std::size_t queue_count() const override { return 5; }
  QueueFigures queue(std::size_t i) const override { return {10 * i, i}; }
};

TrajectorySample pose_at(double t, double x, double y, double yaw_deg, TrajectoryStream s = TrajectoryStream::kLidar) {
  TrajectorySample p;
  p.stream = s;
  p.pose.stamp = from_seconds(t);
  p.pose.pose.translation = {x, y, 0.25};
  const double h = 0.5 * yaw_deg * M_PI / 180.0;
  p.pose.pose.quaternion_xyzw = {0, 0, std::sin(h), std::cos(h)};
  return p;
}

std::vector<DecodedFrame> decoded_with_id(const RecordingBus& bus, MessageId id) {
  std::vector<DecodedFrame> out;
  for (const hal::CanFrame& f : bus.sent) {
    DecodedFrame d;
    EXPECT_EQ(decode(f, d), DecodeStatus::kOk);
    if (f.id == static_cast<std::uint32_t>(id)) out.push_back(d);
  }
  return out;
}

CanConfig lidar_config() {
  CanConfig c;
  c.enabled = true;
  c.pose_stream = CanPoseStream::kLidar;
  return c;
}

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

// A fused pose with its quality: standard deviations of deck x, y and the heading, which
// sensors it rests on, and the state those make.
TrajectorySample fused_at(double t, double var_x, double var_y, double yaw_sigma_deg, bool camera,
                          bool lidar) {
  TrajectorySample p = pose_at(t, 10.0 * t, 0, 0, TrajectoryStream::kFused);
  p.quality.known = true;
  p.quality.position_covariance = {var_x, 0.001, 0.0, var_y, 0.0, 1e-4};
  const double yaw_sigma = yaw_sigma_deg * M_PI / 180.0;
  p.quality.yaw_variance = yaw_sigma * yaw_sigma;
  p.quality.camera_used = camera;
  p.quality.lidar_used = lidar;
  p.quality.coasted = !camera && !lidar;
  return p;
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

TEST(CanPublisher, PeriodicMessagesFollowTheirRatesAndGoRoundTasksAndQueues) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.heartbeat_rate_hz = 10;
  cfg.health_rate_hz = 5;
  cfg.calibration_rate_hz = 1;
  cfg.timing_rate_hz = 10;
  cfg.queue_rate_hz = 10;
  bus.dropped = 7;
  CanPublisher pub(cfg, {false, true, true, false, true}, bus);
  NoFigures figures;
  for (int ms = 0; ms < 2000; ms += 10) pub.tick(from_seconds(100.0 + ms * 1e-3), figures);
  EXPECT_EQ(decoded_with_id(bus, MessageId::kHeartbeat).size(), 20u);
  EXPECT_EQ(decoded_with_id(bus, MessageId::kSensorHealth).size(), 10u);
  EXPECT_EQ(decoded_with_id(bus, MessageId::kCalibrationStatus).size(), 2u);
  const auto timing = decoded_with_id(bus, MessageId::kTaskTiming);
  ASSERT_EQ(timing.size(), 20u);
  for (std::size_t i = 0; i < timing.size(); ++i) EXPECT_EQ(timing[i].values[task_timing::kTaskId], i % 6);
  EXPECT_NEAR(timing[3].values[task_timing::kCpuMean], 1.5, 0.025);
  const auto queues = decoded_with_id(bus, MessageId::kQueueDrops);
  ASSERT_EQ(queues.size(), 20u);
  EXPECT_EQ(queues[2].values[queue_drops::kDropped], 20.0);
  EXPECT_EQ(queues[5].values[queue_drops::kQueueId], kQueueIdCanTx);
  EXPECT_EQ(queues[5].values[queue_drops::kDropped], 7.0);
  const auto health = decoded_with_id(bus, MessageId::kSensorHealth);
  EXPECT_EQ(health[0].values[sensor_health::kCameraReason], 3.0);  // disabled
  EXPECT_EQ(health[0].values[sensor_health::kVoState], 5.0);  // disabled
  const auto hb = decoded_with_id(bus, MessageId::kHeartbeat);
  EXPECT_NEAR(hb.back().values[heartbeat::kUptime], 1.9, 0.05);
  // Counters roll per message.
  for (std::size_t i = 1; i < hb.size(); ++i) EXPECT_EQ(hb[i].counter, (hb[i - 1].counter + 1) % 16);
}

TEST(CanPublisher, CalibrationStatusFollowsTheLiveCalibrationsEstimates) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.calibration_rate_hz = 1;
  PublisherSetup setup{true, true, true, true, true};
  setup.calibration = true;
  CanPublisher pub(cfg, setup, bus);
  NoFigures figures;
  const auto latest = [&bus] { return decoded_with_id(bus, MessageId::kCalibrationStatus).back().values; };
  const auto code = [](CalibState c) { return static_cast<double>(c); };
  pub.tick(from_seconds(10.0), figures);
  EXPECT_EQ(latest()[calibration_status::kCalibState], code(CalibState::kConverging));  // no estimate yet
  EXPECT_EQ(latest()[calibration_status::kExtrinsicAge], 65535.0);                      // not available
  ExtrinsicSample e;
  e.stamp = from_seconds(10.6);
  e.status = CalibrationStatus::kUnobservableAxes;
  pub.on_calibration(e);
  pub.tick(from_seconds(11.0), figures);
  EXPECT_EQ(latest()[calibration_status::kCalibState], code(CalibState::kUnobservableAxes));
  EXPECT_EQ(latest()[calibration_status::kExtrinsicAge], 0.0);
  e.stamp = from_seconds(11.2);
  e.status = CalibrationStatus::kConverged;
  pub.on_calibration(e);
  pub.tick(from_seconds(14.0), figures);
  EXPECT_EQ(latest()[calibration_status::kCalibState], code(CalibState::kConverged));
  EXPECT_EQ(latest()[calibration_status::kExtrinsicAge], 2.0);  // 2.8 s, whole seconds
  e.stamp = from_seconds(14.5);
  e.status = CalibrationStatus::kTrackingChange;
  pub.on_calibration(e);
  pub.tick(from_seconds(100000.0), figures);  // an age past the signal stays below "not available"
  EXPECT_EQ(latest()[calibration_status::kCalibState], code(CalibState::kTrackingChange));
  EXPECT_EQ(latest()[calibration_status::kExtrinsicAge], 65534.0);

  // Without the live calibration it is not running, whatever arrives.
  RecordingBus off_bus;
  CanPublisher off(cfg, {true, true, true, true, true}, off_bus);
  off.on_calibration(e);
  off.tick(from_seconds(15.0), figures);
  const auto off_status = decoded_with_id(off_bus, MessageId::kCalibrationStatus);
  ASSERT_EQ(off_status.size(), 1u);
  EXPECT_EQ(off_status[0].values[calibration_status::kCalibState], code(CalibState::kNotRunning));
  EXPECT_EQ(off_status[0].values[calibration_status::kExtrinsicAge], 65535.0);
}

TEST(CanPublisher, HealthReportsStatesAndTheDegenerateAxis) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  HealthSample lidar_error;
  lidar_error.sensor = SensorId::kLidar;
  lidar_error.state = SensorState::kError;
  pub.on_sensor_health(lidar_error);
  EstimatorHealthSample lo;
  lo.estimator = EstimatorId::kLidarOdometry;
  lo.state = EstimatorState::kDegenerate;
  lo.reason.assign("degenerate along deck yaw: weakest eigenvalue 0.10 < 1.00 (scan-to-scan, 3 lines, 9 planes)");
  pub.on_estimator_health(lo);
  NoFigures figures;
  pub.tick(0, figures);
  const auto health = decoded_with_id(bus, MessageId::kSensorHealth);
  ASSERT_EQ(health.size(), 1u);
  EXPECT_EQ(health[0].values[sensor_health::kLidarState], 2.0);   // error
  EXPECT_EQ(health[0].values[sensor_health::kLidarReason], 1.0);  // read error
  EXPECT_EQ(health[0].values[sensor_health::kLoState], 3.0);      // degenerate
  EXPECT_EQ(health[0].values[sensor_health::kLoDegenerateAxis], 6.0);  // yaw
  EXPECT_EQ(health[0].values[sensor_health::kCameraState], 0.0);  // no report yet
  const auto hb = decoded_with_id(bus, MessageId::kHeartbeat);
  EXPECT_EQ(hb[0].values[heartbeat::kServiceState], 2.0);  // degraded: a sensor in error
}

TEST(CanPublisher, ReceivedCommandsAreDecodedAndReportedBadOnesRejected) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  const MessageSpec& init = message(MessageId::kSetInitialPose);
  bus.inbox.push_back(encode(init, std::vector<double>{-120.5, 12.25, 90.0, 3}, 0).frame);
  hal::CanFrame corrupt = encode(message(MessageId::kReset), std::vector<double>{1}, 0).frame;
  corrupt.data[0] ^= 0x2;
  bus.inbox.push_back(corrupt);
  bus.inbox.push_back(encode(init, std::vector<double>{0, 0, 0, 0}, 5).frame);  // counter jumps 0 -> 5
  NoFigures figures;
  pub.tick(0, figures);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_FALSE(e.error);
  EXPECT_NE(std::string(e.text.c_str()).find("DL_SetInitialPose x=-120.50 m y=12.25 m yaw=90.00 deg spot=3"),
            std::string::npos)
      << e.text.c_str();
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_TRUE(e.error);
  EXPECT_NE(std::string(e.text.c_str()).find("checksum mismatch"), std::string::npos) << e.text.c_str();
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_NE(std::string(e.text.c_str()).find("counter skipped"), std::string::npos) << e.text.c_str();
  EXPECT_FALSE(pub.pop_event(e));
  EXPECT_EQ(pub.stats().rx_rejected, 1u);
  EXPECT_EQ(pub.stats().rx_counter_gaps, 1u);
}

TEST(CanPublisher, ModeRequestsSetTheModeThatTheHeartbeatCarriesAndOnlyLocalizeSendsPoses) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.heartbeat_rate_hz = 10;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  std::vector<ServiceMode> modes;
  pub.set_command_sink([&modes](const DeckCommand& c) {
    if (c.kind == DeckCommand::Kind::kSetMode) modes.push_back(c.mode);
    return true;
  });
  NoFigures figures;
  const MessageSpec& request = message(MessageId::kModeRequest);
  const auto heartbeat_mode = [&bus] {
    return decoded_with_id(bus, MessageId::kHeartbeat).back().values[heartbeat::kMode];
  };
  const auto latest_event = [&pub] {
    CanEvent e, last;
    while (pub.pop_event(e)) last = e;
    return std::string(last.text.c_str());
  };
  pub.tick(from_seconds(1.0), figures);
  EXPECT_EQ(heartbeat_mode(), 1.0);  // Localize from start-up
  pub.on_pose(pose_at(1.0, 1, 0, 0));
  EXPECT_EQ(pub.stats().poses_published, 1u);

  std::uint8_t counter = 0;
  // Received at t (after that tick's cyclic heartbeat); the heartbeat sent on applying it carries the mode.
  const auto send_mode = [&](double mode, double t) {
    bus.inbox.push_back(encode(request, std::vector<double>{mode}, counter++).frame);
    pub.tick(from_seconds(t), figures);
    pub.tick(from_seconds(t + 0.1), figures);
  };
  send_mode(0, 1.1);  // Standby
  EXPECT_NE(latest_event().find("DL_ModeRequest mode=0; now standby"), std::string::npos);
  EXPECT_EQ(heartbeat_mode(), 0.0);
  pub.on_pose(pose_at(1.2, 2, 0, 0));
  send_mode(2, 1.3);  // CalibrateOnly
  EXPECT_EQ(heartbeat_mode(), 2.0);
  pub.on_pose(pose_at(1.4, 3, 0, 0));
  EXPECT_EQ(pub.stats().poses_published, 1u);
  EXPECT_EQ(pub.stats().poses_withheld, 2u);
  send_mode(3, 1.5);  // Maintenance
  EXPECT_NE(latest_event().find("mode=3; now maintenance (the odometries, fusion and the live calibration pause"),
            std::string::npos);
  EXPECT_EQ(heartbeat_mode(), 3.0);
  pub.on_pose(pose_at(1.55, 3.5, 0, 0));
  EXPECT_EQ(pub.stats().poses_withheld, 3u);
  send_mode(6, 1.6);  // outside the table
  EXPECT_NE(latest_event().find("mode=6; not applied: 6 is not in the DBC's Mode table"), std::string::npos);
  EXPECT_EQ(heartbeat_mode(), 3.0);  // still Maintenance
  send_mode(1, 1.7);
  EXPECT_EQ(heartbeat_mode(), 1.0);
  pub.on_pose(pose_at(1.8, 4, 0, 0));
  EXPECT_EQ(pub.stats().poses_published, 2u);
  const auto position = decoded_with_id(bus, MessageId::kPosePosition);
  ASSERT_EQ(position.size(), 2u);
  EXPECT_NEAR(position[1].values[pose_position::kX], 4.0, 0.001);
  const std::vector<ServiceMode> expected = {ServiceMode::kStandby, ServiceMode::kCalibrateOnly,
                                             ServiceMode::kMaintenance, ServiceMode::kLocalize};
  EXPECT_EQ(modes, expected);
}

// The race a HIL run met: the request is read in a tick after that tick's heartbeat, and a pose
// comes before the next tick. On the bus, no pose group may follow a heartbeat saying Standby.
TEST(CanPublisher, AnAppliedModeGoesOutInAHeartbeatAtOnceAndTheCycleRestartsFromThere) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.heartbeat_rate_hz = 10;
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  pub.set_command_sink([](const DeckCommand&) { return true; });
  NoFigures figures;
  const MessageSpec& request = message(MessageId::kModeRequest);
  pub.tick(from_seconds(1.0), figures);  // heartbeat (Localize), next due at 1.1 s
  std::uint8_t counter = 0;
  const auto request_mode = [&](double mode, double t) {
    bus.inbox.push_back(encode(request, std::vector<double>{mode}, counter++).frame);
    pub.tick(from_seconds(t), figures);
  };
  request_mode(0, 1.05);  // Standby, read between two heartbeats: one goes out now
  pub.on_pose(pose_at(1.06, 1, 0, 0));
  pub.tick(from_seconds(1.16), figures);  // the cyclic heartbeat, due at 1.15 s
  request_mode(1, 1.18);                  // Localize, read after that tick's heartbeat
  pub.on_pose(pose_at(1.19, 2, 0, 0));
  pub.tick(from_seconds(1.25), figures);  // not due: the cycle restarted at 1.18 s
  pub.tick(from_seconds(1.29), figures);  // due

  // The bus as a receiver sees it: the pose groups sent while the last heartbeat said Standby.
  int mode = -1, poses_in_standby = 0, poses = 0;
  std::vector<int> heartbeat_modes;
  for (const hal::CanFrame& f : bus.sent) {
    DecodedFrame d;
    ASSERT_EQ(decode(f, d), DecodeStatus::kOk);
    if (f.id == static_cast<std::uint32_t>(MessageId::kHeartbeat)) {
      mode = static_cast<int>(d.values[heartbeat::kMode]);
      heartbeat_modes.push_back(mode);
    } else if (f.id == static_cast<std::uint32_t>(MessageId::kPoseTime)) {
      ++poses;
      if (mode == 0) ++poses_in_standby;
    }
  }
  EXPECT_EQ(heartbeat_modes, (std::vector<int>{1, 0, 0, 1, 1}));
  EXPECT_EQ(poses, 1);  // the one after Localize; the one in Standby was withheld
  EXPECT_EQ(poses_in_standby, 0);
  EXPECT_EQ(pub.stats().poses_withheld, 1u);
}

// The sink of a service whose live calibration is off: it takes all but the calibration's reset.
TEST(CanPublisher, CommandsGoToTheSinkAndEachResetPartSaysWhetherItWasApplied) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  std::vector<DeckCommand> commands;
  pub.set_command_sink([&commands](const DeckCommand& c) {
    if (c.kind == DeckCommand::Kind::kResetCalibration) return false;
    commands.push_back(c);
    return true;
  });
  bus.inbox.push_back(encode(message(MessageId::kSetInitialPose), std::vector<double>{-120.5, 12.25, -45.0, 3}, 0).frame);
  const MessageSpec& reset = message(MessageId::kReset);
  bus.inbox.push_back(encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kFusion)}, 0).frame);
  bus.inbox.push_back(encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kOdometry)}, 1).frame);
  bus.inbox.push_back(encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kAll)}, 2).frame);
  bus.inbox.push_back(encode(message(MessageId::kModeRequest), std::vector<double>{1}, 0).frame);
  NoFigures figures;
  pub.tick(from_seconds(2.5), figures);
  using Kind = DeckCommand::Kind;
  const std::vector<Kind> kinds = {Kind::kSetInitialPose, Kind::kResetFusion, Kind::kResetOdometry, Kind::kResetFusion,
                                   Kind::kResetOdometry, Kind::kSetMode};
  ASSERT_EQ(commands.size(), kinds.size());
  for (std::size_t i = 0; i < kinds.size(); ++i) EXPECT_EQ(commands[i].kind, kinds[i]) << i;
  EXPECT_NEAR(commands[0].x_m, -120.5, 1e-9);
  EXPECT_NEAR(commands[0].y_m, 12.25, 1e-9);
  EXPECT_NEAR(commands[0].yaw_rad, -M_PI / 4, 1e-9);
  EXPECT_EQ(commands[0].parking_spot, 3);
  EXPECT_EQ(commands[0].received, from_seconds(2.5));
  const std::vector<std::string> expected = {
      "handed to fusion", "target=3; fusion restarts at its latest pose",
      "target=1; odometries restart at their latest poses",
      "target=0; fusion restarts at its latest pose; odometries restart at their latest poses; calibration not "
      "applied: off",
      "DL_ModeRequest mode=1; now localize"};
  for (const std::string& text : expected) {
    CanEvent e;
    ASSERT_TRUE(pub.pop_event(e)) << text;
    EXPECT_FALSE(e.error);
    EXPECT_NE(std::string(e.text.c_str()).find(text), std::string::npos) << e.text.c_str();
  }
}

TEST(CanPublisher, WithoutASinkNoCommandIsApplied) {
  RecordingBus bus;
  CanPublisher pub(lidar_config(), {true, true, true, true, true}, bus);
  bus.inbox.push_back(encode(message(MessageId::kSetInitialPose), std::vector<double>{1, 2, 3, 0}, 0).frame);
  bus.inbox.push_back(
      encode(message(MessageId::kReset), std::vector<double>{static_cast<double>(ResetTarget::kCalibration)}, 0).frame);
  NoFigures figures;
  pub.tick(0, figures);
  for (const char* text : {"not applied: fusion is off", "target=2; calibration not applied: off"}) {
    CanEvent e;
    ASSERT_TRUE(pub.pop_event(e)) << text;
    EXPECT_NE(std::string(e.text.c_str()).find(text), std::string::npos) << e.text.c_str();
  }
}

TEST(CanPublisher, AReceivedValueOutsideItsDbcRangeIsRejectedNotApplied) {
  // InitYaw's raw 16 bits reach 327 degrees; the DBC allows [-180, 180].
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  std::vector<DeckCommand> commands;
  pub.set_command_sink([&commands](const DeckCommand& c) {
    commands.push_back(c);
    return true;
  });
  // The project's encoder saturates at the limit, so the out-of-range raw value is packed by hand.
  const MessageSpec& init = message(MessageId::kSetInitialPose);
  hal::CanFrame out_of_range = encode(init, std::vector<double>{10, 2, 180.0, 0}, 0).frame;
  Payload payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = out_of_range.data[i];
  ASSERT_FALSE(pack_raw(init.fields[set_initial_pose::kYaw], 18100, payload));  // 181.00 degrees, fits 16 bits
  payload[7] = 0;
  payload[7] = frame_checksum(out_of_range.id, payload);
  for (std::size_t i = 0; i < payload.size(); ++i) out_of_range.data[i] = payload[i];
  bus.inbox.push_back(out_of_range);
  bus.inbox.push_back(encode(init, std::vector<double>{10, 2, 180.0, 0}, 1).frame);
  NoFigures figures;
  pub.tick(0, figures);
  ASSERT_EQ(commands.size(), 1u);  // only the second
  EXPECT_NEAR(commands[0].yaw_rad, M_PI, 1e-9);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_TRUE(e.error);
  EXPECT_NE(std::string(e.text.c_str()).find("DL_SetInitialPose rejected: InitYaw = 181 outside its range [-180, 180]"),
            std::string::npos)
      << e.text.c_str();
  EXPECT_EQ(pub.stats().rx_rejected, 1u);
}

TEST(CanPublisher, WithoutACommandSinkTheInitialPoseIsReportedNotApplied) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  bus.inbox.push_back(encode(message(MessageId::kSetInitialPose), std::vector<double>{1, 2, 3, 0}, 0).frame);
  NoFigures figures;
  pub.tick(0, figures);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_NE(std::string(e.text.c_str()).find("not applied: fusion is off"), std::string::npos) << e.text.c_str();
}

TEST(CanPublisher, ABusThatRefusesFramesIsReportedOncePerEpisode) {
  RecordingBus bus;
  bus.status = hal::CanStatus::kError;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  NoFigures figures;
  for (int i = 0; i < 5; ++i) pub.tick(from_seconds(i), figures);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_TRUE(e.error);
  EXPECT_STREQ(e.text.c_str(), "bus test error");
  EXPECT_FALSE(pub.pop_event(e));
  EXPECT_GT(pub.stats().frames_refused, 0u);
}

TEST(CanPoseAngles, YawPitchRollOfAKnownRotation) {
  // R = Rz(0.3) Ry(-0.2) Rx(0.1) as a quaternion (z, then y, then x factors multiplied).
  const double y = 0.3, p = -0.2, r = 0.1;
  const double cy = std::cos(y / 2), sy = std::sin(y / 2), cp = std::cos(p / 2), sp = std::sin(p / 2),
               cr = std::cos(r / 2), sr = std::sin(r / 2);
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
