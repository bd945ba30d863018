#pragma once
// deckloc's CAN messages, as config/deckloc.dbc declares them. This table and the DBC must agree;
// tests/hil/dbc_check.py reads the DBC independently and compares it with frames this code makes.
// Each message's payload fields come first, in the order of its enum below; every message then
// ends with the rolling counter (bits 52-55) and the checksum (byte 7), see can_codec.hpp.
#include <cstdint>

#include "firmware_app/can/can_signal.hpp"

namespace deckloc::app::can {

enum class Direction : std::uint8_t { kTransmit, kReceive };

struct MessageSpec {
  const char* name;
  std::uint32_t id;  // 11-bit standard id; a lower id wins arbitration
  Direction direction;
  int default_cycle_ms;  // the DBC's GenMsgCycleTime; 0 for event messages
  ConstSpan<SignalSpec> fields;  // payload fields, without counter and checksum
};

// Message ids.
enum class MessageId : std::uint32_t {
  kPoseTime = 0x100,
  kPosePosition = 0x101,
  kPoseAttitude = 0x102,
  kVelocity = 0x103,
  kPoseQuality = 0x104,
  kSensorHealth = 0x110,
  kCalibrationStatus = 0x111,
  kTaskTiming = 0x112,
  kQueueDrops = 0x113,
  kHeartbeat = 0x120,
  kSetInitialPose = 0x200,
  kReset = 0x201,
  kModeRequest = 0x202,
};

// Signal order within each message (index into MessageSpec::fields).
namespace pose_time { enum : std::size_t { kPoseStamp, kPoseSource, kPoseValid }; }
namespace pose_position { enum : std::size_t { kX, kY, kZ }; }
namespace pose_attitude { enum : std::size_t { kYaw, kPitch, kRoll }; }
namespace velocity { enum : std::size_t { kVelX, kVelY, kYawRate, kValid }; }
namespace pose_quality { enum : std::size_t { kStdX, kStdY, kStdYaw, kFusionState, kCameraUsed, kLidarUsed }; }
namespace sensor_health {
enum : std::size_t {
  kCameraState, kCameraReason, kLidarState, kLidarReason, kImuState, kImuReason, kVoState, kLoState,
  kLoDegenerateAxis
};
}
namespace calibration_status { enum : std::size_t { kCalibState, kExtrinsicAge }; }
namespace task_timing { enum : std::size_t { kTaskId, kCpuMean, kWallP99, kWallMax, kDeadlineSlips }; }
namespace queue_drops { enum : std::size_t { kQueueId, kDropped, kHighWater }; }
namespace heartbeat { enum : std::size_t { kServiceState, kMode, kUptime, kCanTxDropped, kSaturatedSignals }; }
namespace set_initial_pose { enum : std::size_t { kX, kY, kYaw, kParkingSpot }; }
namespace reset { enum : std::size_t { kTarget }; }
namespace mode_request { enum : std::size_t { kMode }; }

// Value tables (VAL_ in the DBC).
enum class PoseSource : std::uint8_t { kFused = 0, kLidar = 1, kVisual = 2, kPredicted = 3 };
enum class FusionState : std::uint8_t { kNotAvailable = 0, kFused = 1, kDegraded = 2, kSingleSensor = 3, kLost = 4 };
enum class SensorStateCode : std::uint8_t { kUnknown = 0, kOk = 1, kError = 2, kEnded = 3 };
enum class SensorReasonCode : std::uint8_t { kNone = 0, kReadError = 1, kEndOfStream = 2, kDisabled = 3 };
enum class EstimatorStateCode : std::uint8_t {
  kUnknown = 0, kOk = 1, kWeak = 2, kDegenerate = 3, kLost = 4, kDisabled = 5, kPaused = 6
};
enum class DegenerateAxis : std::uint8_t { kNone = 0, kX, kY, kZ, kRoll, kPitch, kYaw };
enum class CalibState : std::uint8_t {
  kNotRunning = 0, kConverging = 1, kConverged = 2, kTrackingChange = 3, kUnobservableAxes = 4
};
enum class ServiceState : std::uint8_t { kStarting = 0, kRunning = 1, kDegraded = 2, kStopping = 3, kFault = 4 };
enum class ResetTarget : std::uint8_t { kAll = 0, kOdometry = 1, kCalibration = 2, kFusion = 3 };
enum class ModeRequest : std::uint8_t { kStandby = 0, kLocalize = 1, kCalibrateOnly = 2, kMaintenance = 3 };
inline constexpr int kQueueIdCanTx = 5;        // QueueId of the CAN transmit queue
// StdX / StdY / StdYaw and ExtrinsicAge say "not available" with their top raw value (the
// signal's maximum).

// The counter and checksum every message ends with.
extern const SignalSpec kCounterSignal;
extern const SignalSpec kChecksumSignal;

// Every message, transmitted and received, in id order.
ConstSpan<MessageSpec> message_set();
// nullptr when deckloc has no message with this id.
const MessageSpec* find_message(std::uint32_t id);
const MessageSpec& message(MessageId id);

}  // namespace deckloc::app::can
