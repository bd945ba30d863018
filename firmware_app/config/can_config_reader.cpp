#include "firmware_app/config/can_config_reader.hpp"

#include <string>

#include "firmware_app/config/config_numbers.hpp"

namespace deckloc::app {
namespace {

constexpr NumberRange kPoseRateHz = NumberRange::above(0, 1000);
constexpr NumberRange kStatusRateHz = NumberRange::above(0, 100);
constexpr NumberRange kTxQueueFrames = NumberRange::closed(1, 4096);
constexpr NumberRange kTxDeadlineMs = NumberRange::above(0, 10000);
constexpr NumberRange kReconnectMs = NumberRange::above(0, 60000);
constexpr std::size_t kMaxInterfaceName = 15;  // IFNAMSIZ - 1

const ChoiceTable<CanPoseStream>& pose_stream_choices() {
  static const ChoiceTable<CanPoseStream> choices = {{"fused", CanPoseStream::kFused},
                                                     {"lidar", CanPoseStream::kLidar},
                                                     {"visual", CanPoseStream::kVisual},
                                                     {"predicted", CanPoseStream::kPredicted}};
  return choices;
}

}  // namespace

void read_can(FieldReader& top, CanConfig& can) {
  FieldReader reader = top.section("can");
  reader.read_flag("enabled", can.enabled);
  reader.read_text("interface", can.interface);
  reader.read_flag("fd", can.fd);
  reader.read_choice("pose_stream", can.pose_stream, pose_stream_choices());
  reader.read_number("pose_rate_hz", can.pose_rate_hz, kPoseRateHz);
  reader.read_number("health_rate_hz", can.health_rate_hz, kStatusRateHz);
  reader.read_number("calibration_rate_hz", can.calibration_rate_hz, kStatusRateHz);
  reader.read_number("timing_rate_hz", can.timing_rate_hz, kStatusRateHz);
  reader.read_number("queue_rate_hz", can.queue_rate_hz, kStatusRateHz);
  reader.read_number("heartbeat_rate_hz", can.heartbeat_rate_hz, kStatusRateHz);
  reader.read_whole_number("tx_queue_frames", can.tx_queue_frames, kTxQueueFrames);
  reader.read_number("tx_deadline_ms", can.tx_deadline_ms, kTxDeadlineMs);
  reader.read_number("reconnect_interval_ms", can.reconnect_interval_ms, kReconnectMs);
  if (can.interface.empty() || can.interface.size() > kMaxInterfaceName) {
    reader.fail(reader.path_of("interface"), "must be a network interface name", can.interface,
                "1-" + std::to_string(kMaxInterfaceName) + " characters");
  }
  reader.finish();
}

void put_can(YAML::Emitter& out, const CanConfig& can) {
  out << YAML::Key << "can" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << can.enabled;
  out << YAML::Key << "interface" << YAML::Value << YAML::DoubleQuoted << can.interface;
  out << YAML::Key << "fd" << YAML::Value << can.fd;
  out << YAML::Key << "pose_stream" << YAML::Value << choice_name(pose_stream_choices(), can.pose_stream);
  auto number = [&out](const char* key, double v) { out << YAML::Key << key << YAML::Value << format_number(v); };
  number("pose_rate_hz", can.pose_rate_hz);
  number("health_rate_hz", can.health_rate_hz);
  number("calibration_rate_hz", can.calibration_rate_hz);
  number("timing_rate_hz", can.timing_rate_hz);
  number("queue_rate_hz", can.queue_rate_hz);
  number("heartbeat_rate_hz", can.heartbeat_rate_hz);
  out << YAML::Key << "tx_queue_frames" << YAML::Value << can.tx_queue_frames;
  number("tx_deadline_ms", can.tx_deadline_ms);
  number("reconnect_interval_ms", can.reconnect_interval_ms);
  out << YAML::EndMap;
}

}  // namespace deckloc::app
