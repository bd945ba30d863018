// The CAN publisher's periodic status messages against a recording bus: their rates, the task
// and queue rounds, the calibration status, sensor health, and a bus that refuses frames.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "can_publisher_test_support.hpp"

namespace deckloc::app::can {
namespace {

using namespace test;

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
  for (std::size_t i = 0; i < timing.size(); ++i)
    EXPECT_EQ(timing[i].values[task_timing::kTaskId], i % 6);
  EXPECT_NEAR(timing[3].values[task_timing::kCpuMean], 1.5, 0.025);
  const auto queues = decoded_with_id(bus, MessageId::kQueueDrops);
  ASSERT_EQ(queues.size(), 20u);
  EXPECT_EQ(queues[2].values[queue_drops::kDropped], 20.0);
  EXPECT_EQ(queues[5].values[queue_drops::kQueueId], kQueueIdCanTx);
  EXPECT_EQ(queues[5].values[queue_drops::kDropped], 7.0);
  const auto health = decoded_with_id(bus, MessageId::kSensorHealth);
  EXPECT_EQ(health[0].values[sensor_health::kCameraReason], 3.0);  // disabled
  EXPECT_EQ(health[0].values[sensor_health::kVoState], 5.0);       // disabled
  const auto hb = decoded_with_id(bus, MessageId::kHeartbeat);
  EXPECT_NEAR(hb.back().values[heartbeat::kUptime], 1.9, 0.05);
  // Counters roll per message.
  for (std::size_t i = 1; i < hb.size(); ++i)
    EXPECT_EQ(hb[i].counter, (hb[i - 1].counter + 1) % 16);
}

TEST(CanPublisher, CalibrationStatusFollowsTheLiveCalibrationsEstimates) {
  RecordingBus bus;
  CanConfig cfg = lidar_config();
  cfg.calibration_rate_hz = 1;
  PublisherSetup setup{true, true, true, true, true};
  setup.calibration = true;
  CanPublisher pub(cfg, setup, bus);
  NoFigures figures;
  const auto latest = [&bus] {
    return decoded_with_id(bus, MessageId::kCalibrationStatus).back().values;
  };
  const auto code = [](CalibState c) { return static_cast<double>(c); };
  pub.tick(from_seconds(10.0), figures);
  EXPECT_EQ(latest()[calibration_status::kCalibState],
            code(CalibState::kConverging));                         // no estimate yet
  EXPECT_EQ(latest()[calibration_status::kExtrinsicAge], 65535.0);  // not available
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
  lo.reason.assign(
      "degenerate along deck yaw: weakest eigenvalue 0.10 < 1.00 (scan-to-scan, 3 lines, 9 "
      "planes)");
  pub.on_estimator_health(lo);
  NoFigures figures;
  pub.tick(0, figures);
  const auto health = decoded_with_id(bus, MessageId::kSensorHealth);
  ASSERT_EQ(health.size(), 1u);
  EXPECT_EQ(health[0].values[sensor_health::kLidarState], 2.0);        // error
  EXPECT_EQ(health[0].values[sensor_health::kLidarReason], 1.0);       // read error
  EXPECT_EQ(health[0].values[sensor_health::kLoState], 3.0);           // degenerate
  EXPECT_EQ(health[0].values[sensor_health::kLoDegenerateAxis], 6.0);  // yaw
  EXPECT_EQ(health[0].values[sensor_health::kCameraState], 0.0);       // no report yet
  const auto hb = decoded_with_id(bus, MessageId::kHeartbeat);
  EXPECT_EQ(hb[0].values[heartbeat::kServiceState], 2.0);  // degraded: a sensor in error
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

}  // namespace
}  // namespace deckloc::app::can
