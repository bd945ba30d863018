// The CAN publisher's received commands against a recording bus: decoding and rejection, the
// modes and the heartbeat that announces them, and what the command sink is handed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "can_publisher_test_support.hpp"

namespace deckloc::app::can {
namespace {

using namespace test;

TEST(CanPublisher, ReceivedCommandsAreDecodedAndReportedBadOnesRejected) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  const MessageSpec& init = message(MessageId::kSetInitialPose);
  bus.inbox.push_back(encode(init, std::vector<double>{-120.5, 12.25, 90.0, 3}, 0).frame);
  hal::CanFrame corrupt = encode(message(MessageId::kReset), std::vector<double>{1}, 0).frame;
  corrupt.data[0] ^= 0x2;
  bus.inbox.push_back(corrupt);
  bus.inbox.push_back(
      encode(init, std::vector<double>{0, 0, 0, 0}, 5).frame);  // counter jumps 0 -> 5
  NoFigures figures;
  pub.tick(0, figures);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_FALSE(e.error);
  EXPECT_NE(std::string(e.text.c_str())
                .find("DL_SetInitialPose x=-120.50 m y=12.25 m yaw=90.00 deg spot=3"),
            std::string::npos)
      << e.text.c_str();
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_TRUE(e.error);
  EXPECT_NE(std::string(e.text.c_str()).find("checksum mismatch"), std::string::npos)
      << e.text.c_str();
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_NE(std::string(e.text.c_str()).find("counter skipped"), std::string::npos)
      << e.text.c_str();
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
  // Received at t (after that tick's cyclic heartbeat); the heartbeat sent on applying it carries
  // the mode.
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
  EXPECT_NE(latest_event().find(
                "mode=3; now maintenance (the odometries, fusion and the live calibration pause"),
            std::string::npos);
  EXPECT_EQ(heartbeat_mode(), 3.0);
  pub.on_pose(pose_at(1.55, 3.5, 0, 0));
  EXPECT_EQ(pub.stats().poses_withheld, 3u);
  send_mode(6, 1.6);  // outside the table
  EXPECT_NE(latest_event().find("mode=6; not applied: 6 is not in the DBC's Mode table"),
            std::string::npos);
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
  bus.inbox.push_back(
      encode(message(MessageId::kSetInitialPose), std::vector<double>{-120.5, 12.25, -45.0, 3}, 0)
          .frame);
  const MessageSpec& reset = message(MessageId::kReset);
  bus.inbox.push_back(
      encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kFusion)}, 0).frame);
  bus.inbox.push_back(
      encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kOdometry)}, 1).frame);
  bus.inbox.push_back(
      encode(reset, std::vector<double>{static_cast<double>(ResetTarget::kAll)}, 2).frame);
  bus.inbox.push_back(encode(message(MessageId::kModeRequest), std::vector<double>{1}, 0).frame);
  NoFigures figures;
  pub.tick(from_seconds(2.5), figures);
  using Kind = DeckCommand::Kind;
  const std::vector<Kind> kinds = {Kind::kSetInitialPose, Kind::kResetFusion,
                                   Kind::kResetOdometry,  Kind::kResetFusion,
                                   Kind::kResetOdometry,  Kind::kSetMode};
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
      "target=0; fusion restarts at its latest pose; odometries restart at their latest poses; "
      "calibration not "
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
  bus.inbox.push_back(
      encode(message(MessageId::kSetInitialPose), std::vector<double>{1, 2, 3, 0}, 0).frame);
  bus.inbox.push_back(encode(message(MessageId::kReset),
                             std::vector<double>{static_cast<double>(ResetTarget::kCalibration)}, 0)
                          .frame);
  NoFigures figures;
  pub.tick(0, figures);
  for (const char* text :
       {"not applied: fusion is off", "target=2; calibration not applied: off"}) {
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
  ASSERT_FALSE(pack_raw(init.fields[set_initial_pose::kYaw], 18100,
                        payload));  // 181.00 degrees, fits 16 bits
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
  EXPECT_NE(std::string(e.text.c_str())
                .find("DL_SetInitialPose rejected: InitYaw = 181 outside its range [-180, 180]"),
            std::string::npos)
      << e.text.c_str();
  EXPECT_EQ(pub.stats().rx_rejected, 1u);
}

TEST(CanPublisher, WithoutACommandSinkTheInitialPoseIsReportedNotApplied) {
  RecordingBus bus;
  const CanConfig cfg = lidar_config();
  CanPublisher pub(cfg, {true, true, true, true, true}, bus);
  bus.inbox.push_back(
      encode(message(MessageId::kSetInitialPose), std::vector<double>{1, 2, 3, 0}, 0).frame);
  NoFigures figures;
  pub.tick(0, figures);
  CanEvent e;
  ASSERT_TRUE(pub.pop_event(e));
  EXPECT_NE(std::string(e.text.c_str()).find("not applied: fusion is off"), std::string::npos)
      << e.text.c_str();
}

}  // namespace
}  // namespace deckloc::app::can
