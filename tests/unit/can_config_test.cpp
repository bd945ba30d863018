// The `can:` config section: defaults, values, errors that name the key, and the effective
// config written back.
#include <gtest/gtest.h>

#include "config_test_support.hpp"

namespace deckloc::app::config_test {
namespace {

TEST(CanConfig, OffByDefaultWithTheDbcRates) {
  const ServiceConfig cfg = load_config_from_string(kMinimalConfig, kTestSource, {});
  EXPECT_FALSE(cfg.can.enabled);
  EXPECT_EQ(cfg.can.pose_stream, CanPoseStream::kFused);
  EXPECT_EQ(cfg.can.pose_rate_hz, 10.0);
  EXPECT_EQ(cfg.can.interface, "can0");
}

TEST(CanConfig, ReadsEveryKeyAndWritesThemBack) {
  const std::string yaml = kMinimalConfig +
                           "can: {enabled: true, interface: vcan0, fd: true, pose_stream: lidar, pose_rate_hz: 20,"
                           " health_rate_hz: 2, calibration_rate_hz: 0.5, timing_rate_hz: 3, queue_rate_hz: 4,"
                           " heartbeat_rate_hz: 5, tx_queue_frames: 8, tx_deadline_ms: 12, reconnect_interval_ms: 250}\n";
  const ServiceConfig cfg = load_config_from_string(yaml, kTestSource, {});
  EXPECT_TRUE(cfg.can.enabled);
  EXPECT_EQ(cfg.can.interface, "vcan0");
  EXPECT_TRUE(cfg.can.fd);
  EXPECT_EQ(cfg.can.pose_stream, CanPoseStream::kLidar);
  EXPECT_EQ(cfg.can.pose_rate_hz, 20.0);
  EXPECT_EQ(cfg.can.calibration_rate_hz, 0.5);
  EXPECT_EQ(cfg.can.tx_queue_frames, 8);
  EXPECT_EQ(cfg.can.reconnect_interval_ms, 250.0);
  const ServiceConfig again = load_config_from_string(to_yaml(cfg), kTestSource, {});
  EXPECT_EQ(again.can.interface, "vcan0");
  EXPECT_EQ(again.can.pose_stream, CanPoseStream::kLidar);
  EXPECT_EQ(again.can.health_rate_hz, 2.0);
  EXPECT_EQ(again.can.queue_rate_hz, 4.0);
  EXPECT_EQ(again.can.tx_deadline_ms, 12.0);
  EXPECT_TRUE(again.can.fd);
}

TEST(CanConfig, BadValuesNameTheKeyAndTheAllowedRange) {
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "can: {pose_stream: gps}\n"),
                           {"can.pose_stream", "gps", "fused", "lidar", "visual"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "can: {pose_rate_hz: 0}\n"), {"can.pose_rate_hz", "0"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "can: {interface: a_name_much_too_long}\n"),
                           {"can.interface", "a_name_much_too_long", "1-15 characters"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "can: {tx_queue_frames: 0}\n"), {"can.tx_queue_frames"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "can: {rate: 3}\n"), {"can.rate", "unknown key"}));
}

TEST(CanConfig, OverridesGoThroughTheSameChecks) {
  const ServiceConfig cfg =
      load_config_from_string(kMinimalConfig, kTestSource, {"can.enabled=true", "can.pose_stream=visual"});
  EXPECT_TRUE(cfg.can.enabled);
  EXPECT_EQ(cfg.can.pose_stream, CanPoseStream::kVisual);
  EXPECT_EQ(load_config_from_string(kMinimalConfig, kTestSource, {"can.pose_stream=predicted"})
                .can.pose_stream,
            CanPoseStream::kPredicted);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"can.pose_stream=smoothed"}),
                           {"can.pose_stream", "smoothed"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"can.heartbeat_rate_hz=500"}), {"can.heartbeat_rate_hz", "500"}));
}

}  // namespace
}  // namespace deckloc::app::config_test
