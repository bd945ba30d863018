#include "firmware_app/can/can_message_set.hpp"

#include <array>
#include <stdexcept>

namespace deckloc::app::can {

const SignalSpec kCounterSignal{"Counter", 52, 4, false, 1, 0, 0, 15};
const SignalSpec kChecksumSignal{"Checksum", 56, 8, false, 1, 0, 0, 255};

namespace {

// Shorthands: unsigned and signed fields; the limits are those of the DBC.
constexpr SignalSpec u(const char* n, int start, int len, double f, double lo, double hi) {
  return {n, start, len, false, f, 0, lo, hi};
}
constexpr SignalSpec s(const char* n, int start, int len, double f, double lo, double hi) {
  return {n, start, len, true, f, 0, lo, hi};
}

constexpr std::array kPoseTime = {u("PoseStamp", 0, 32, 1, 0, 4294967295.0), u("PoseSource", 32, 2, 1, 0, 3),
                                  u("PoseValid", 34, 1, 1, 0, 1)};
constexpr std::array kPosePosition = {s("PosX", 0, 20, 0.001, -524.288, 524.287),
                                      s("PosY", 20, 20, 0.001, -524.288, 524.287),
                                      s("PosZ", 40, 12, 0.01, -20.48, 20.47)};
constexpr std::array kPoseAttitude = {s("Yaw", 0, 16, 0.01, -180, 180), s("Pitch", 16, 16, 0.01, -90, 90),
                                      s("Roll", 32, 16, 0.01, -180, 180)};
constexpr std::array kVelocity = {s("VelX", 0, 16, 0.001, -32.768, 32.767), s("VelY", 16, 16, 0.001, -32.768, 32.767),
                                  s("YawRate", 32, 16, 0.01, -327.68, 327.67), u("VelValid", 48, 1, 1, 0, 1)};
constexpr std::array kPoseQuality = {u("StdX", 0, 8, 0.01, 0, 2.55),      u("StdY", 8, 8, 0.01, 0, 2.55),
                                     u("StdYaw", 16, 8, 0.05, 0, 12.75),   u("FusionState", 24, 3, 1, 0, 7),
                                     u("CameraUsed", 27, 1, 1, 0, 1),     u("LidarUsed", 28, 1, 1, 0, 1)};
constexpr std::array kSensorHealth = {u("CameraState", 0, 2, 1, 0, 3),  u("CameraReason", 2, 4, 1, 0, 15),
                                      u("LidarState", 6, 2, 1, 0, 3),   u("LidarReason", 8, 4, 1, 0, 15),
                                      u("ImuState", 12, 2, 1, 0, 3),    u("ImuReason", 14, 4, 1, 0, 15),
                                      u("VoState", 18, 3, 1, 0, 7),     u("LoState", 21, 3, 1, 0, 7),
                                      u("LoDegenerateAxis", 24, 3, 1, 0, 7)};
constexpr std::array kCalibrationStatus = {u("CalibState", 0, 3, 1, 0, 7), u("ExtrinsicAge", 8, 16, 1, 0, 65535)};
constexpr std::array kTaskTiming = {u("TaskId", 0, 4, 1, 0, 15), u("CpuMean", 4, 12, 0.05, 0, 204.75),
                                    u("WallP99", 16, 12, 0.05, 0, 204.75), u("WallMax", 28, 12, 0.05, 0, 204.75),
                                    u("DeadlineSlips", 40, 12, 1, 0, 4095)};
constexpr std::array kQueueDrops = {u("QueueId", 0, 4, 1, 0, 15), u("Dropped", 4, 24, 1, 0, 16777215),
                                    u("HighWater", 28, 16, 1, 0, 65535)};
constexpr std::array kHeartbeat = {u("ServiceState", 0, 3, 1, 0, 7), u("Mode", 3, 3, 1, 0, 7),
                                   u("Uptime", 8, 24, 0.1, 0, 1677721.5), u("CanTxDropped", 32, 12, 1, 0, 4095),
                                   u("SaturatedSignals", 44, 8, 1, 0, 255)};
constexpr std::array kSetInitialPose = {s("InitX", 0, 16, 0.01, -327.68, 327.67), s("InitY", 16, 16, 0.01, -327.68, 327.67),
                                        s("InitYaw", 32, 16, 0.01, -180, 180), u("ParkingSpot", 48, 4, 1, 0, 15)};
constexpr std::array kReset = {u("ResetTarget", 0, 2, 1, 0, 3)};
constexpr std::array kModeRequest = {u("Mode", 0, 3, 1, 0, 7)};

constexpr auto kTx = Direction::kTransmit;
constexpr auto kRx = Direction::kReceive;
const std::array kMessages = {
    MessageSpec{"DL_PoseTime", 0x100, kTx, 100, kPoseTime},
    MessageSpec{"DL_PosePosition", 0x101, kTx, 100, kPosePosition},
    MessageSpec{"DL_PoseAttitude", 0x102, kTx, 100, kPoseAttitude},
    MessageSpec{"DL_Velocity", 0x103, kTx, 100, kVelocity},
    MessageSpec{"DL_PoseQuality", 0x104, kTx, 100, kPoseQuality},
    MessageSpec{"DL_SensorHealth", 0x110, kTx, 200, kSensorHealth},
    MessageSpec{"DL_CalibrationStatus", 0x111, kTx, 1000, kCalibrationStatus},
    MessageSpec{"DL_TaskTiming", 0x112, kTx, 100, kTaskTiming},
    MessageSpec{"DL_QueueDrops", 0x113, kTx, 100, kQueueDrops},
    MessageSpec{"DL_Heartbeat", 0x120, kTx, 100, kHeartbeat},
    MessageSpec{"DL_SetInitialPose", 0x200, kRx, 0, kSetInitialPose},
    MessageSpec{"DL_Reset", 0x201, kRx, 0, kReset},
    MessageSpec{"DL_ModeRequest", 0x202, kRx, 0, kModeRequest},
};

}  // namespace

ConstSpan<MessageSpec> message_set() { return kMessages; }

const MessageSpec* find_message(std::uint32_t id) {
  for (const MessageSpec& m : kMessages) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

const MessageSpec& message(MessageId id) {
  const MessageSpec* m = find_message(static_cast<std::uint32_t>(id));
  if (m == nullptr) throw std::logic_error("CAN message table has no id " + std::to_string(static_cast<std::uint32_t>(id)));
  return *m;
}

}  // namespace deckloc::app::can
