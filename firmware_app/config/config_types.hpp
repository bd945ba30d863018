#pragma once
// The service configuration as plain typed structs. It is read from YAML once at start-up
// (config_loader.hpp), validated completely, and then frozen: the running loop only ever sees a
// `const ServiceConfig&`. Every default below is the value used when the YAML omits the key; keys
// marked "required" have no default and must be given.
#include <array>
#include <string>
#include <vector>

#include "firmware_app/config/can_config.hpp"

namespace deckloc::app {

enum class BackendKind { kReplay, kSim, kHardware };
enum class LoopMode { kLockStep, kRealTime };

// A rigid transform as written in config: translation in metres, roll/pitch/yaw in degrees
// (applied as R = Rz(yaw) * Ry(pitch) * Rx(roll)). Degrees only in config (DESIGN.md).
// YAML: {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}, each exactly 3 numbers; either key may be
// omitted (zeros).
struct TransformConfig {
  std::array<double, 3> xyz_m{0.0, 0.0, 0.0};    // each [-100, 100]: a mount on the airframe
  std::array<double, 3> rpy_deg{0.0, 0.0, 0.0};  // roll, yaw [-180, 180]; pitch [-90, 90]
};

struct CameraConfig {
  bool enabled = true;
  double rate_hz = 30.0;       // (0, 240]; nominal frame rate, used for deadlines
  int max_width = 1920;        // [16, 8192]; image pools are sized for this
  int max_height = 1080;       // [16, 8192]
  // Intrinsics: taken from the backend (KITTI calib.txt, the simulator) when it provides them;
  // these values are used only when it does not. 0 = not given.
  // fx, fy [0, 100000] px; cx, cy [0, 8192] px; baseline_m [0, 10].
  double fx = 0, fy = 0, cx = 0, cy = 0, baseline_m = 0;
  TransformConfig T_body_camera;  // camera optical frame in the body frame
};

struct LidarConfig {
  bool enabled = true;
  double rate_hz = 10.0;        // (0, 100]
  int beams = 32;               // [0, 256]; 0 = unknown, rings recovered from elevation
  int max_points = 140000;      // [1000, 2000000]; scan pools are sized for this
  double min_range_m = 0.3;     // [0, 10]
  double max_range_m = 130.0;   // (min_range_m, 1000]
  // Replay: calib.txt's Tr (velodyne -> cam0), when the sequence has one, takes precedence.
  TransformConfig T_body_lidar;
};

struct ImuConfig {
  bool enabled = true;
  double rate_hz = 100.0;  // (0, 2000]
  // The IMU's frame (its samples' axes and the point whose specific force it measures) in the
  // body frame; identity = at the body origin with body axes. The simulator mounts its IMU here.
  TransformConfig T_body_imu;
};

struct SensorsConfig {
  CameraConfig camera;
  LidarConfig lidar;
  ImuConfig imu;
};

struct ReplayConfig {
  // Required when backend = replay (--set replay.sequence_dir=PATH); a KITTI odometry sequence.
  // A relative path is relative to the current working directory, not to the config file.
  std::string sequence_dir;
  std::string ground_truth_file;    // optional; default: the sequence's poses/NN.txt if present
  double playback_speed = 1.0;      // (0, 100]; real-time mode only: 2 = twice as fast
};

enum class SeaStateKind { kCalm, kModerate, kRough };
enum class LightingKind { kDay, kDusk, kNight, kFog, kGlare };
enum class SimFaultKindConfig { kLidarDropout, kCameraFreeze, kLighting };
enum class MountedSensor { kCamera, kLidar };

// A fault the simulator injects: no lidar scans, a frozen camera (the last image repeated with
// new timestamps), or a change of lighting (night, fog, glare) for the interval.
struct SimFaultConfig {
  SimFaultKindConfig kind = SimFaultKindConfig::kLidarDropout;  // lidar_dropout|camera_freeze|lighting
  double start_s = 0;     // [0, 3600]
  double duration_s = 0;  // (0, 3600]
  LightingKind lighting = LightingKind::kNight;  // kind lighting only
};

// A step of a sensor's mount (the online calibration must follow it): applied in the sensor's
// own axes, blended in over ramp_s.
struct MountShiftConfig {
  MountedSensor sensor = MountedSensor::kCamera;  // camera | lidar
  double start_s = 0;   // [0, 3600]
  double ramp_s = 0.2;  // (0, 10]
  TransformConfig step; // xyz_m within +-1 m, rpy_deg within +-10 deg
};

struct SimConfig {
  std::string scenario_name = "nominal";  // required when backend = sim; names the run
  int seed = 1;                           // [0, 2^31-1]
  double duration_s = 0;                  // [0, 3600]; 0 = the taxi path's own duration
  // The deck scene (config/scenes/*.yaml). A relative path is relative to the directory of the
  // config file given with --config; empty = the installation's config/scenes/carrier_deck.yaml.
  std::string scene_file;
  SeaStateKind sea_state = SeaStateKind::kModerate;  // calm | moderate | rough
  double shake_scale = 1.0;     // [0, 10]; airframe shake relative to the default amplitudes
  LightingKind lighting = LightingKind::kDay;        // day | dusk | night | fog | glare
  // (0, 1]: renders at this fraction of the paper's 1920x1080, keeping the field of view (the
  // focal length in pixels and the principal point scale with it). For fast tests.
  double camera_scale = 1.0;
  // The taxi route on the deck: [x_m, y_m, speed_to_next_mps] in the deck frame, at least two;
  // empty = the simulator's default route. x within the deck's +-170 m, y within +-50 m, speed
  // [0, 5] m/s (the last waypoint's speed is unused: the aircraft stops there).
  std::vector<std::array<double, 3>> route;
  std::vector<SimFaultConfig> faults;
  std::vector<MountShiftConfig> mount_shifts;
};

struct LoopConfig {
  LoopMode mode = LoopMode::kLockStep;  // lockstep|realtime
  double max_duration_s = 0;  // [0, 86400]; 0 = until the input ends or a signal arrives
  bool lock_memory = true;    // mlockall when permitted; a warning when not
  // false: no task thread is pinned, whatever threads[].cpu and
  // visual_odometry.bundle_adjustment.cpu say. For runs side by side on a shared machine (the
  // scenario checks): the configured placement is the target's.
  bool pin_threads = true;
};

// Capacities of every queue and pool; allocated once at start-up, never grown. When a queue is
// full its oldest entry is dropped and counted.
struct CapacityConfig {
  int stereo_frame_pool = 6;   // [2, 64]
  int lidar_scan_pool = 6;     // [2, 64]
  int camera_queue = 4;        // [1, 1024]
  int lidar_queue = 4;         // [1, 1024]
  int imu_queue = 256;         // [1, 65536]
  int odometry_queue = 64;     // [1, 65536]
  // [1, 65536]; the odometries' motions to the calibration task, drained once per calibration
  // period (1 s: ~40 motions at 30 + 10 Hz); full, it drops the oldest (counted), never blocking.
  int calibration_queue = 128;
  int output_queue = 1024;     // [1, 65536]
};

enum class TaskTrigger { kSensor, kQueue, kPeriodic };

// One row of the static thread table. YAML: a sequence of {name, cpu, priority, trigger,
// period_ms, deadline_ms}; name and trigger are required; trigger: sensor|queue|periodic.
// cpu is not checked against this machine's core count: validation does not look at the machine,
// so one config file serves the target and a development machine alike.
struct ThreadConfig {
  std::string name;         // one of the service's tasks (see task_names()), each exactly once
  int cpu = -1;             // [-1, 255]; -1 = no pinning
  int priority = 0;         // [0, 99]; SCHED_FIFO priority, 0 = normal scheduling
  TaskTrigger trigger = TaskTrigger::kQueue;
  double period_ms = 0;     // periodic tasks: (0, 10000]; others: must be 0
  double deadline_ms = 0;   // [0, 10000]; 0 = the period, or the input's sample period
};

// Lidar odometry (issue 4, paper section 3.2). The defaults are those of
// estimation/lidar_odometry/lidar_odometry_config.hpp, which documents each one; only the
// values worth tuning per installation are keys here.
struct LidarOdometryTaskConfig {
  bool enabled = true;
  // T_deck_body at the first scan: where the estimate starts (estimators never see ground truth).
  // Default identity: the trajectory is then in a deck frame placed at the start pose.
  TransformConfig initial_pose;
  bool deskew = true;
  int map_every_n_scans = 1;          // [1, 100]; scan-to-map refinement every n-th scan
  double edge_threshold = 0.015;      // (0, 1]; smoothness c (eq. 13) above: edge candidate
  double planar_threshold = 0.005;    // (0, edge_threshold); c below: planar candidate
  int edges_per_sector = 4;           // [0, 100]; of 6 sectors per ring
  int planes_per_sector = 8;          // [1, 200]
  double min_range_m = 1.0;           // [0, 50]; closer returns (the airframe) are ignored
  double max_range_m = 100.0;         // (min_range_m, 1000]
  double huber_loss_m = 0.05;         // (0, 10]; robust loss scale on each residual
  double edge_weight = 1.0;           // (0, 10]; point-to-line relative to point-to-plane
  // Paint points (deck markings seen in the intensity): [0, 100], 0 switches them off; and the
  // weight of their point-to-line residuals, (0, 10].
  double paint_contrast = 2.5;
  double paint_weight = 2.0;
  int max_iterations = 10;            // [1, 100]; Ceres iterations per solve
  // Degeneracy: a direction with less information than this (scaled normal-matrix eigenvalue,
  // ~ the number of perfectly aligned constraints) is degenerate and keeps its prediction; with
  // a motion prior only when some direction is below unobserved_eigenvalue, above which the
  // solve weighs the scene's weak pull (estimation/lidar_odometry/lidar_odometry_config.hpp).
  double degenerate_eigenvalue = 2.0;     // (0, 1e6]
  double unobserved_eigenvalue = 2.0;  // (0, degenerate_eigenvalue]; unset: degenerate_eigenvalue
  int map_keyframes = 12;                 // [1, 200]; local map capacity, allocated at start-up
  int map_points_per_keyframe = 6000;     // [100, 200000]
  double map_voxel_m = 0.4;               // (0, 10]
  double keyframe_distance_m = 2.0;       // (0, 100]
  double keyframe_angle_deg = 5.0;        // (0, 180]
  // IMU-aided prediction (estimation/lidar_odometry/inertial_prediction.hpp): between sweeps the
  // gyro's rotation and the accelerometer's velocity change, when sensors.imu is enabled (its axes
  // are the body's, at the body origin); otherwise, and for any sweep the samples do not cover,
  // constant velocity. The errors are 1 sigma of what the IMU leaves unexplained against the deck
  // (the ship's tilt leaks 0.1 m/s^2 of gravity per 0.6 degrees; the ship's rotation rates).
  bool imu_aided = true;
  double imu_accel_error_mps2 = 0.2;      // (0, 10]
  double imu_gyro_error_radps = 0.01;     // (0, 1]
  // With imu_aided: each sweep deskewed with the gyro's rotation within it (and its lever arm)
  // instead of a constant velocity (estimation/lidar_odometry/inertial_deskew.hpp).
  bool imu_deskew = true;
  // Time constant over which that deskew's correction for the ship's turn is smoothed.
  double imu_deskew_correction_s = 0.5;   // [0, 10]
};

// Visual odometry (issue 5, paper section 3.1). The algorithm's parameters are the defaults of
// estimation/visual_odometry/visual_odometry_config.hpp, which documents each one.
enum class BundleAdjustmentMode { kThread, kInline };

// Where the local bundle adjustment (eq. 12) runs. thread: its own task (local_ba_task.hpp) on
// `cpu` at SCHED_FIFO `priority` (below tracking, so it only takes the time tracking leaves);
// tracking never waits for it in real time, and in lock-step takes each result at the next
// keyframe, so runs stay deterministic. inline: in the visual odometry task right after each
// keyframe (tracking waits; for comparison and for a single-core target).
struct BundleAdjustmentTaskConfig {
  BundleAdjustmentMode mode = BundleAdjustmentMode::kThread;
  int cpu = 1;       // [-1, 255]; -1 = no pinning
  int priority = 5;  // [0, 99]; 0 = normal scheduling
};

struct VisualOdometryTaskConfig {
  bool enabled = true;
  // T_deck_body at the first frame, as for the lidar odometry. Default identity.
  TransformConfig initial_pose;
  BundleAdjustmentTaskConfig bundle_adjustment;
};

// Camera-lidar calibration (issue 6, paper section 2; estimation/calibration/). Used by the offline
// `deckloc calibrate`; the MI algorithm's other parameters are the documented defaults of
// estimation/calibration/mutual_information_config.hpp.
struct CalibrationConfig {
  // [1, 50]; lidar scans (each with its nearest image) aggregated into one MI histogram, spread
  // evenly over the sequence. More frames, more points in the camera's view.
  int max_frames = 5;
  double max_translation_offset_m = 0.20;  // (0, 2]; MI search box around the initial guess, per axis
  double max_rotation_offset_deg = 6.0;    // (0, 45]
  int min_projected_points = 150;          // [10, 10000000]; fewer in view and MI refuses
  // (0, 10000]; lidar returns farther than this are left out of MI: far returns' intensity follows
  // incidence and range fall-off more than albedo, and MI rose by moving them onto the sky.
  double max_range_m = 40.0;
  // [0, 200]; an extra, coarsest search level with this image blur (0 = none) before the library's
  // two, so a 3-degree start error (~70 px at 960x540 on the deck camera) is inside its basin
  // (measured on nominal: 16 px left 5- and 20-frame runs 1.7 degrees off in roll, 48 px diverged).
  double capture_blur_px = 24.0;

  // The live calibration task of `deckloc run` (hand-eye over a sliding window of motion pairs,
  // estimation/calibration/online_hand_eye_calibration.hpp). It solves once per period of the
  // `calibration` thread in the thread table.
  bool online = true;
  int window_pairs = 60;                  // [4, 1000]; motion pairs in each solve (the latest)
  double pair_span_s = 0.5;               // (0, 10]; a motion pair spans at least this long
  double max_interpolation_gap_s = 0.25;  // (0, 5]; no camera pose is interpolated across a longer gap
  int min_new_pairs = 2;                  // [1, 1000]; new pairs since the last solve before the next
  double rotation_sigma_deg = 0.115;      // (0, 10]; 1 sigma of one odometry motion's rotation
  double translation_sigma_m = 0.01;      // (0, 1]; 1 sigma of one odometry motion's translation
  double change_gate_chi2 = 22.46;        // (0, 1000]; tracker gate on d^2 (6 dof; 99.9 %)
  int change_confirmations = 2;           // [1, 16]; consecutive updates outside the gate = a mount change
  // Each solve also tests its newest pairs alone against the rest of the window (a mount shift is
  // confirmed within seconds, not when the window has turned over): this many pairs, 0 = off
  // ([0, window_pairs / 2]: tested once the window holds twice as many), and the gate on the drop
  // of their cost when X's rotation is fitted to them alone (chi-square, 3 dof; 16.27 = 99.9 %).
  int recent_change_pairs = 8;            // [0, window_pairs / 2]
  double recent_change_gate_chi2 = 16.27; // (0, 1000]
  // A knock in one pair's rotation (estimation/calibration/mount_step_detector.hpp): a pair whose
  // rotation disagrees with the estimate by more than step_gate_deg (0 = off) and whose
  // disagreement persists over step_confirm_pairs more pairs restarts the estimate at the knocked
  // mount, with the given 1 sigma.
  double step_gate_deg = 1.0;              // [0, 90]
  int step_confirm_pairs = 2;              // [1, 16]
  double step_translation_sigma_m = 0.03;  // (0, 1]
  double step_rotation_sigma_deg = 0.2;    // (0, 10]
  // A direction of the extrinsic whose 1 sigma from the window's motions alone exceeds these is
  // held where the estimate has it (estimation/calibration/unobserved_direction_hold.hpp); 0 = that
  // part is never held (the solve's value, however weakly observed, moves the estimate).
  double hold_translation_std_m = 0.05;  // [0, 10]
  double hold_rotation_std_deg = 1.0;    // [0, 90]
  // Hand the estimate to fusion (as T_body_camera = T_body_lidar T_camera_lidar^-1, the lidar mount
  // kept as configured) when its status is converged or tracking a change. Off by default: its
  // translation is unobserved by taxiing (on `nominal` the status stays at unobservable axes, so
  // nothing is handed over), and on CI-size `extrinsic_shift`, where it is handed over after the
  // knock, fused was 0.036 / 0.080 m against 0.033 / 0.071 with fusion's own mount step.
  bool apply_to_fusion = false;
  // overlay.png: the lidar scan at or after overlay_at_s (seconds after the first sample, [0,
  // 86400]) and the camera frame nearest its mid-sweep, drawn at the end of the run with the
  // latest estimate.
  bool write_overlay = true;
  double overlay_at_s = 10.0;
};

// How one odometry's trajectory errs, for fusion (estimation/fusion/fusion_config.hpp
// OdometryErrorConfig): white noise around a trajectory whose frame drifts as a random walk.
struct OdometryErrorTaskConfig {
  double pose_sigma_m = 0.005;           // (0, 10]; white position noise per node
  double pose_sigma_deg = 0.017;         // (0, 90]; white attitude noise per node
  double drift_m_per_sqrt_s = 0.006;     // (0, 10]; random walk of the trajectory's frame
  double drift_deg_per_sqrt_s = 0.01;    // (0, 90]
  double reported_walk_scale = 1.0;  // (0, 1e6]; on the reported translation covariance in the walk
  double reported_rotation_walk_scale = 0.2;  // (0, 1e6]; on the reported rotation covariance in it
};

// The body on the deck, for fusion (estimation/fusion/fusion_config.hpp DeckContactConfig).
struct DeckContactTaskConfig {
  bool enabled = true;
  double sigma_height_m = 0.05;  // (0, 10]; height about the initial pose's
  double sigma_tilt_deg = 0.5;   // (0, 90]; roll and pitch about level
};

// Fusion (issue 7, paper section 4): the sliding-window factor graph over lidar-rate nodes. The
// parameters are those of estimation/fusion/fusion_config.hpp, which documents each one.
struct FusionTaskConfig {
  bool enabled = true;
  // T_deck_body at the first node. Default identity, as for the odometries.
  TransformConfig initial_pose;
  int window_nodes = 10;                  // [3, 200]; fixed-lag window, allocated at start-up
  double motion_sigma_xy_m = 0.25;        // (0, 10]; eq. 17 sigma on x and y per node interval
  double motion_sigma_yaw_deg = 1.5;      // (0, 90]; eq. 17 sigma on yaw per node interval
  double motion_min_probability = 0.75;   // (0, 1); eq. 17: p(S) below this is a failure
  double disagreement_gate_sigma = 3.09;  // (0, 20]; chi-square gate at this normal quantile
  int disagreement_window_intervals = 10; // [0, 32]; the gate over this many intervals (0 = off)
  // The gyro as the third witness when the two disagree, and the camera mount's step it shows
  // (fusion_config.hpp GyroArbiterConfig, CameraMountStepConfig); used when sensors.imu is on.
  bool gyro_arbiter = true;
  double gyro_rate_error_horizontal_deg_s = 2.0;  // (0, 90]; the ship's roll/pitch rate, 1 sigma
  double gyro_rate_error_vertical_deg_s = 0.3;    // (0, 90]; about the body's z axis
  bool camera_mount_step = true;
  // The gyro's rotation between nodes as a factor (fusion_config.hpp GyroFactorConfig): about the
  // body's x and y weighed by gyro_rate_error_horizontal_deg_s, about z by this (an RMS, where the
  // arbiter's vertical error bounds a gate).
  bool gyro_factor = true;
  double gyro_factor_rate_error_vertical_deg_s = 0.6;  // (0, 90]
  int readmit_intervals = 5;              // [1, 1000]; passing intervals before re-admission
  bool visual_weak_is_failure = true;     // visual odometry "weak" leaves the camera out
  double visual_covariance_scale = 1.0;   // (0, 1e6]; on the visual odometry's covariances
  double lidar_covariance_scale = 1.0;    // (0, 1e6]; on the lidar odometry's covariances
  bool lidar_map_factors = true;          // scan-to-map motions as factors (fusion_config.hpp)
  OdometryErrorTaskConfig visual_error;   // measured (config/base.yaml, fusion_config.hpp)
  OdometryErrorTaskConfig lidar_error{0.015, 0.06, 0.035, 0.05, 4.0, 1.0};
  DeckContactTaskConfig deck_contact;
  int max_iterations = 10;                // [1, 100]; Ceres iterations per node
};

struct OutputConfig {
  double pose_rate_hz = 50.0;    // (0, 1000]; rate of the forward-predicted pose output
  bool write_groundtruth = true;
  bool write_report = true;
};

// Top-level YAML keys: include (config_include.hpp), backend, loop, sensors, replay, sim, capacity,
// threads, visual_odometry, lidar_odometry, calibration, fusion, output, can. At least one of the camera and the lidar must be enabled.
struct ServiceConfig {
  std::string source_file;  // the YAML file this came from (for messages); not a YAML key
  BackendKind backend = BackendKind::kReplay;  // required: replay|sim|hardware
  LoopConfig loop;
  SensorsConfig sensors;
  ReplayConfig replay;
  SimConfig sim;
  CapacityConfig capacity;
  std::vector<ThreadConfig> threads;  // required: every task exactly once
  VisualOdometryTaskConfig visual_odometry;
  LidarOdometryTaskConfig lidar_odometry;
  CalibrationConfig calibration;
  FusionTaskConfig fusion;
  OutputConfig output;
  CanConfig can;  // can_config.hpp
};

// The tasks of the service, in the order of the data flow. The thread table must name each once.
inline const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = {"acquisition", "visual_odometry", "lidar_odometry",
                                                 "fusion",      "calibration",     "output"};
  return names;
}

}  // namespace deckloc::app
