#pragma once
// What flows through the service's queues. Everything is fixed-size; images and scans travel as
// handles into pools allocated at start-up.
#include <array>
#include <cstdint>
#include <cstring>
#include <variant>

#include "firmware_app/runtime/fixed_pool.hpp"
#include "firmware_app/runtime/service_mode.hpp"
#include "hal/messages.hpp"

namespace deckloc::app {

using StereoFramePool = FixedPool<hal::StereoFrame>;
using LidarScanPool = FixedPool<hal::LidarScan>;

struct CameraMessage {
  StereoFramePool::Handle frame;
};

struct LidarMessage {
  LidarScanPool::Handle scan;
};

enum class EstimatorId : std::uint8_t { kVisualOdometry, kLidarOdometry };
// kPaused: the service mode stops the estimator (service_mode.hpp); it publishes nothing then.
enum class EstimatorState : std::uint8_t { kOk, kWeak, kDegenerate, kLost, kPaused };

// A relative motion estimated by one odometry between two of its sample times, in its own sensor
// frame, with a 6x6 covariance (translation, rotation) — the input of fusion — and the health the
// odometry reported with it. has_motion = false: a health report alone (visual tracking lost),
// stamped at to_stamp, so that fusion learns of the loss without waiting for a timeout.
struct OdometryMessage {
  enum class Source : std::uint8_t { kVisualFrame, kVisualKeyframe, kLidarScan, kLidarMap };
  Source source = Source::kVisualFrame;
  TimeNs from_stamp = 0;
  TimeNs to_stamp = 0;
  bool has_motion = true;
  hal::Pose3 motion;  // T_from_to
  std::array<double, 36> covariance{};  // row-major; right perturbation of motion, [t; theta]
  EstimatorState health = EstimatorState::kOk;
  // kDegenerate: the weakest direction [t; theta] in the sensor frame at to_stamp (unit), and
  // whether the motion along it is the odometry's IMU-aided prediction.
  std::array<double, 6> degenerate_direction{};
  bool degenerate_direction_inertial = false;
};

// A bounded text field: messages carry no heap strings.
template <std::size_t N>
struct FixedText {
  std::array<char, N> chars{};
  void assign(const char* s) {
    std::strncpy(chars.data(), s, N - 1);
    chars[N - 1] = '\0';
  }
  const char* c_str() const { return chars.data(); }
};

// kPredicted: the latest fused node carried forward by the visual increments since, at
// output.pose_rate_hz (fusion_task.cpp).
enum class TrajectoryStream : std::uint8_t { kGroundTruth, kFused, kVisual, kLidar, kPredicted };

// What fusion knows of one of its poses (kFused, kPredicted): the uncertainty in deck axes
// (deck_pose_uncertainty.hpp) and which sensors' motions it rests on. The odometries' own
// trajectories carry none (known = false): they have no absolute covariance.
struct PoseQuality {
  bool known = false;
  std::array<double, 6> position_covariance{};   // deck x, y, z: xx, xy, xz, yy, yz, zz (m²)
  double yaw_variance = 0;                       // the heading (rad²)
  bool camera_used = false, lidar_used = false;  // the sensor's motion entered this pose
  bool coasted = false;                          // no sensor did: the motion model carried it
};

struct TrajectorySample {
  TrajectoryStream stream = TrajectoryStream::kGroundTruth;
  hal::PoseStamped pose;
  PoseQuality quality;
};

enum class SensorId : std::uint8_t { kCamera, kLidar, kImu, kGroundTruth };
enum class SensorState : std::uint8_t { kOk, kError, kEnded };

struct HealthSample {
  TimeNs stamp = 0;
  SensorId sensor = SensorId::kCamera;
  SensorState state = SensorState::kOk;
  FixedText<160> reason;
};

// The health of an estimator, published when it changes: lidar odometry reports ok, degenerate
// (along which deck axis) or lost, with the reason. Written to health.csv beside the sensors'.

struct EstimatorHealthSample {
  TimeNs stamp = 0;
  EstimatorId estimator = EstimatorId::kLidarOdometry;
  EstimatorState state = EstimatorState::kOk;
  FixedText<160> reason;
};

// Fusion's health, published when it changes: ok (every sensor's factors used), a sensor
// excluded (which, and why: its own health, the motion-model test, the disagreement gate, no data,
// or waiting out the re-admission hysteresis), or coasting on the motion model (none used).
enum class FusionState : std::uint8_t { kOk, kSensorExcluded, kCoasting, kPaused };

struct FusionHealthSample {
  TimeNs stamp = 0;
  FusionState state = FusionState::kOk;
  FixedText<160> reason;
};

struct TimingSample {
  std::uint8_t task = 0;  // index into the thread table
  TimeNs data_stamp = 0;  // time of the input that triggered the activation
  TimeNs wall_ns = 0;
  TimeNs cpu_ns = 0;
  bool slipped = false;
};

// A command from another computer on the CAN bus, decoded by the output task: DL_SetInitialPose
// (the deck handler's parking spot) and a DL_Reset that includes fusion go to the fusion task,
// which applies them before its next message; the other resets and DL_ModeRequest are counts and
// a mode the tasks read (Pipeline).
struct DeckCommand {
  // kResetOdometry: both odometries restart at their latest poses; kResetCalibration: the online
  // calibration starts again from the configured mount (DL_Reset's targets; All is all three);
  // kSetMode: the service goes to `mode` (service_mode.hpp).
  enum class Kind : std::uint8_t { kSetInitialPose, kResetFusion, kResetOdometry, kResetCalibration, kSetMode };
  Kind kind = Kind::kSetInitialPose;
  TimeNs received = 0;                  // the loop's clock when the frame was decoded
  double x_m = 0, y_m = 0, yaw_rad = 0; // kSetInitialPose: the body's place and heading on deck
  int parking_spot = 0;                 // kSetInitialPose: the DBC's ParkingSpot (0 = unspecified)
  ServiceMode mode = ServiceMode::kLocalize;  // kSetMode
};

// The online calibration's estimate of T_camera_lidar (issue 6), one per published update: what
// the calibration task hands to fusion through its seqlock slot and to extrinsic.csv.
enum class CalibrationStatus : std::uint8_t { kConverging, kConverged, kTrackingChange, kUnobservableAxes };

// The hand-off to fusion (Pipeline::calibration_slot): the latest estimate with its full covariance.
struct CalibrationHandoff {
  TimeNs stamp = 0;                     // data time of the newest motion pair in the solve
  hal::Pose3 T_camera_lidar;            // maps lidar points into the camera's optical frame
  std::array<double, 36> covariance{};  // row-major, of [dt, dw] in the camera frame (m^2, rad^2)
  CalibrationStatus status = CalibrationStatus::kConverging;
};

// The row of extrinsic.csv for one published estimate (the output queue carries no 6x6).
struct ExtrinsicSample {
  TimeNs stamp = 0;
  std::uint64_t version = 0;            // the slot's version this estimate was published as
  hal::Pose3 T_camera_lidar;            // the tracked estimate (what fusion is handed)
  hal::Pose3 hand_eye_T_camera_lidar;   // this update's window solve, before the tracker
  std::array<double, 6> std_dev{};      // sqrt of the covariance's diagonal: m, m, m, rad, rad, rad
  CalibrationStatus status = CalibrationStatus::kConverging;
  bool hand_eye_ok = false;             // this update's hand-eye solve succeeded
  std::uint32_t pairs = 0;              // motion pairs in the solve's window
  std::uint32_t changes_detected = 0;   // mount changes the tracker has detected so far
  double solve_cpu_ms = 0.0;            // CPU time of this update's hand-eye solve
  // The newest pairs' change test (recent_pairs_change_test.hpp): its statistic, against the gate
  // calibration.recent_change_gate_chi2; negative when it did not run.
  double recent_change_statistic = -1.0;
  // Directions the update gave no information along because the window does not observe them
  // (estimation/calibration/unobserved_direction_hold.hpp): held where the estimate had them.
  std::uint8_t held_translation = 0, held_rotation = 0;
};

using OutputRecord = std::variant<std::monostate, TrajectorySample, HealthSample, TimingSample,
                                  EstimatorHealthSample, FusionHealthSample, ExtrinsicSample>;

const char* to_string(SensorId s);
const char* to_string(SensorState s);
const char* to_string(EstimatorId e);
const char* to_string(EstimatorState s);
const char* to_string(FusionState s);
const char* to_string(CalibrationStatus s);

}  // namespace deckloc::app
