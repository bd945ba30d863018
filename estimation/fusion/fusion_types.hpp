#pragma once
// What the fusion library takes in and gives out. Plain values: the service converts its queue
// messages to these, and a test builds them directly.
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

enum class Sensor : int { kCamera = 0, kLidar = 1 };
inline constexpr int kSensorCount = 2;

enum class MeasurementKind { kVisualFrame, kVisualKeyframe, kLidarScan, kLidarMap };

// The odometry's own view of its health when it produced the measurement.
enum class OdometryHealth { kOk, kWeak, kDegenerate, kLost };

// One odometry result: the motion T_from_to between two of its sample times in its own sensor
// frame (camera optical frame, lidar frame), its covariance (right perturbation, translation
// first), and the health it reported. has_motion = false: a health report alone (e.g. tracking
// lost), which carries no motion.
struct OdometryMeasurement {
  MeasurementKind kind = MeasurementKind::kVisualFrame;
  double from_s = 0, to_s = 0;
  bool has_motion = true;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();
  OdometryHealth health = OdometryHealth::kOk;
  // kDegenerate: the weakest direction [t; θ] in the sensor frame at to_s (need not be unit).
  Vector6d degenerate_direction = Vector6d::Zero();
  // kDegenerate: the motion along that direction is the odometry's own inertial prediction (the
  // lidar odometry's IMU-aided one, which keeps it there), not a constant-velocity guess.
  bool degenerate_direction_inertial = false;
};

// Why a sensor's factors were or were not used over the latest node interval.
enum class SensorVerdict {
  kUsed,               // its factors are in the graph
  kUsedPartly,         // in the graph except along its degenerate direction
  kNoData,             // nothing from it covers the interval
  kOwnHealth,          // its odometry says lost or weak
  kMotionModel,        // eq. 17: p(S) below the threshold
  kDisagreement,       // chi-square gate against the other sensor
  kGyroDisagreement,   // the same, and its rotation alone disagrees with the gyro's
  kWindowDisagreement, // the same gate on the motions composed over the last intervals
  kRecovering,         // passes again, waiting out the re-admission hysteresis
  kUsedAlone,          // failed the motion model, but used: no other sensor was left
};
inline constexpr std::size_t kSensorVerdictCount = 10;
static_assert(static_cast<std::size_t>(SensorVerdict::kUsedAlone) + 1 == kSensorVerdictCount,
              "kSensorVerdictCount counts every SensorVerdict");
const char* to_string(SensorVerdict v);
const char* to_string(Sensor s);
// Whether the sensor's factors entered the node (wholly, partly or alone).
inline bool factors_used(SensorVerdict v) {
  return v == SensorVerdict::kUsed || v == SensorVerdict::kUsedPartly ||
         v == SensorVerdict::kUsedAlone;
}

// What the camera-mount step tracker (camera_mount_step.hpp) did at a node.
enum class MountStepEvent { kNone, kStepApplied, kStepConfirmed, kStepUndone };
const char* to_string(MountStepEvent e);

struct SensorStatus {
  bool admitted = true;  // the gate's state after this interval
  SensorVerdict verdict = SensorVerdict::kNoData;
  double motion_probability = 1.0;  // eq. 17 for this interval's motion (1 when none)
  double disagreement_chi2 = 0.0;   // against the other sensor (0 when not tested)
  double chi2_threshold = 0.0;
  double window_chi2 = 0.0;  // the window disagreement test's (0 when not tested)
  double window_chi2_threshold = 0.0;
  double gyro_chi2 = 0.0;  // its rotation against the gyro's, when the sensors disagreed (else 0)
  double gyro_chi2_threshold = 0.0;
  // The sensor's motion over the interval in the body frame and its covariance, as tested
  // (measured = false when it had none): for diagnostics and the run report.
  bool measured = false;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();
};

// The fused pose at one node (lidar rate): T_deck_body, its covariance (right perturbation,
// translation first, body frame) and each sensor's state.
struct FusedPose {
  double stamp_s = 0;
  Eigen::Isometry3d T_deck_body = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();
  SensorStatus sensors[kSensorCount];
  // No sensor passed: the motion model carried the node. In a prediction (predicted()): the
  // camera's frames since the node were not taken, the node's motion carried it.
  bool coasted = false;
  // The camera's mount as fusion maps its motions with after this node, and what the mount-step
  // tracker did (a step applied, confirmed or undone) at it.
  MountStepEvent camera_mount_event = MountStepEvent::kNone;
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();
};

// What the estimator did over its life (FusionEstimator::counters()).
struct FusionCounters {
  std::uint64_t nodes = 0;
  std::uint64_t coasted_nodes = 0;
  std::uint64_t factors_outside_window = 0;  // a measurement whose start node has left the window
  std::uint64_t visual_spans_rejected = 0;   // longer than max_visual_span_s
  std::uint64_t pending_overflow = 0;        // more waiting nodes than the pending storage holds
  std::uint64_t solves_not_converged = 0;
  std::uint64_t restarts = 0;                // restart_at() calls
  std::uint64_t camera_mount_steps = 0;      // steps of the camera's mount applied (mount_step_)
  std::uint64_t camera_mount_steps_undone = 0;
  std::uint64_t gyro_factors = 0;            // node intervals the gyro's rotation tied (config_.gyro_factor)
  std::uint64_t gyro_intervals_uncovered = 0;  // ones its samples did not cover (a gap, none yet)
};

}  // namespace deckloc::est::fusion
