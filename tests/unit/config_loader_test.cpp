// The schema checks of the config loader: every kind of bad value is rejected with one line that
// names the file, the key path, the value and what is allowed.
#include <gtest/gtest.h>

#include "tests/unit/config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::kMinimalConfig;
using config_test::load_error;

ServiceConfig load_minimal_with(const std::string& extra,
                                const std::vector<std::string>& overrides = {}) {
  return load_config_from_string(kMinimalConfig + extra, config_test::kTestSource, overrides);
}

TEST(ConfigLoader, MinimalConfigKeepsTheDocumentedDefaults) {
  const ServiceConfig cfg = load_minimal_with("");
  const ServiceConfig defaults;
  EXPECT_EQ(cfg.source_file, "test.yaml");
  EXPECT_EQ(cfg.backend, BackendKind::kSim);
  EXPECT_EQ(cfg.loop.mode, defaults.loop.mode);
  EXPECT_EQ(cfg.sensors.camera.rate_hz, defaults.sensors.camera.rate_hz);
  EXPECT_EQ(cfg.sensors.lidar.max_points, defaults.sensors.lidar.max_points);
  EXPECT_EQ(cfg.capacity.imu_queue, defaults.capacity.imu_queue);
  EXPECT_EQ(cfg.sim.scenario_name, defaults.sim.scenario_name);
  ASSERT_EQ(cfg.threads.size(), task_names().size());
}

TEST(ConfigLoader, ReadsEveryKindOfValue) {
  const ServiceConfig cfg = load_minimal_with(
      "loop: {mode: realtime, max_duration_s: 12.5, lock_memory: false, pin_threads: false}\n"
      "sensors:\n"
      "  camera: {rate_hz: 15, max_width: 800, fx: 718.856, "
      "T_body_camera: {xyz_m: [0.1, -0.2, +1.5], rpy_deg: [-90, 0, -90]}}\n"
      "  lidar: {enabled: false, beams: 0, min_range_m: 1, max_range_m: 80}\n"
      "  imu: {rate_hz: 200, T_body_imu: {xyz_m: [3, 0, 1.2], rpy_deg: [180, 0, 0]}}\n"
      "replay: {sequence_dir: /data/kitti/00, playback_speed: 2}\n"
      "sim: {scenario_name: lidar_dropout, seed: 42, duration_s: 1e2}\n"
      "capacity: {output_queue: 4096}\n"
      "output: {pose_rate_hz: 100, write_report: false}\n"
      "lidar_odometry: {imu_deskew: false}\n");
  EXPECT_EQ(cfg.loop.mode, LoopMode::kRealTime);
  EXPECT_EQ(cfg.loop.max_duration_s, 12.5);
  EXPECT_FALSE(cfg.loop.lock_memory);
  EXPECT_FALSE(cfg.loop.pin_threads);
  EXPECT_EQ(cfg.sensors.camera.rate_hz, 15);
  EXPECT_EQ(cfg.sensors.camera.max_width, 800);
  EXPECT_EQ(cfg.sensors.camera.fx, 718.856);
  EXPECT_EQ(cfg.sensors.camera.T_body_camera.xyz_m, (std::array<double, 3>{0.1, -0.2, 1.5}));
  EXPECT_EQ(cfg.sensors.camera.T_body_camera.rpy_deg, (std::array<double, 3>{-90, 0, -90}));
  EXPECT_FALSE(cfg.sensors.lidar.enabled);
  EXPECT_EQ(cfg.sensors.lidar.beams, 0);
  EXPECT_EQ(cfg.sensors.lidar.max_range_m, 80);
  EXPECT_EQ(cfg.sensors.imu.rate_hz, 200);
  EXPECT_EQ(cfg.sensors.imu.T_body_imu.xyz_m, (std::array<double, 3>{3, 0, 1.2}));
  EXPECT_EQ(cfg.sensors.imu.T_body_imu.rpy_deg, (std::array<double, 3>{180, 0, 0}));
  EXPECT_EQ(cfg.replay.sequence_dir, "/data/kitti/00");
  EXPECT_EQ(cfg.replay.playback_speed, 2);
  EXPECT_EQ(cfg.sim.scenario_name, "lidar_dropout");
  EXPECT_EQ(cfg.sim.seed, 42);
  EXPECT_EQ(cfg.sim.duration_s, 100);
  EXPECT_EQ(cfg.capacity.output_queue, 4096);
  EXPECT_EQ(cfg.output.pose_rate_hz, 100);
  EXPECT_FALSE(cfg.output.write_report);
  EXPECT_TRUE(cfg.output.write_groundtruth);
  EXPECT_FALSE(cfg.lidar_odometry.imu_deskew);
  EXPECT_TRUE(ServiceConfig{}.lidar_odometry.imu_deskew);
}

TEST(ConfigLoader, EmptySectionKeepsDefaults) {
  const ServiceConfig cfg = load_minimal_with("loop:\nsensors:\n  camera:\n");
  EXPECT_EQ(cfg.loop.mode, LoopMode::kLockStep);
  EXPECT_TRUE(cfg.sensors.camera.enabled);
}

TEST(ConfigErrors, UnknownTopLevelKeyListsAllowedKeys) {
  EXPECT_EQ(load_error(kMinimalConfig + "outptu: {}\n"),
            "test.yaml:9: outptu: unknown key (allowed keys: include, backend, loop, sensors, "
            "replay, sim, capacity, threads, visual_odometry, lidar_odometry, calibration, fusion, output, can)");
}

TEST(ConfigErrors, UnknownNestedKeyNamesItsFullPathAndTheKeysAtThatLevel) {
  EXPECT_EQ(load_error(kMinimalConfig + "sensors:\n  camera:\n    fps: 30\n"),
            "test.yaml:11: sensors.camera.fps: unknown key (allowed keys: enabled, rate_hz, "
            "max_width, max_height, fx, fy, cx, cy, baseline_m, T_body_camera)");
  EXPECT_TRUE(contains_all(
      load_error(kMinimalConfig + "sensors:\n  lidar:\n    T_body_lidar: {xyz: [0, 0, 0]}\n"),
      {"test.yaml:11: sensors.lidar.T_body_lidar.xyz: unknown key", "xyz_m, rpy_deg"}));
}

TEST(ConfigErrors, MisspeltRequiredKeyIsReportedAsTheMisspelling) {
  const std::string yaml = "backnd: sim\n" + kMinimalConfig.substr(kMinimalConfig.find("threads"));
  EXPECT_TRUE(contains_all(load_error(yaml), {"test.yaml:1: backnd: unknown key", "backend"}));
}

TEST(ConfigErrors, WrongTypeSaysWhatWasExpected) {
  EXPECT_EQ(
      load_error(kMinimalConfig + "sensors:\n  camera:\n    rate_hz: fast\n"),
      "test.yaml:11: sensors.camera.rate_hz: expected a number (got 'fast'; allowed (0, 240])");
  EXPECT_EQ(
      load_error(kMinimalConfig + "sensors:\n  camera:\n    rate_hz: [30]\n"),
      "test.yaml:11: sensors.camera.rate_hz: expected a number (got '[30]'; allowed (0, 240])");
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "capacity: {camera_queue: 2.5}\n"),
                           {"capacity.camera_queue: expected a whole number", "got '2.5'"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "replay: {sequence_dir: [a, b]}\n"),
                           {"replay.sequence_dir: expected text", "got '[a, b]'"}));
}

TEST(ConfigErrors, QuotedNumberIsTextNotANumber) {
  EXPECT_TRUE(
      contains_all(load_error(kMinimalConfig + "output: {pose_rate_hz: \"50\"}\n"),
                   {"output.pose_rate_hz: expected a number, not quoted text", "got '50'"}));
}

TEST(ConfigErrors, NotANumberAndInfinityAreRejected) {
  for (const std::string value : {".nan", "nan", ".inf", "inf", "1e999", "0x10", ""}) {
    EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "output: {pose_rate_hz: " + value + "}\n"),
                             {"output.pose_rate_hz: expected a number"}))
        << value;
  }
}

TEST(ConfigErrors, SectionThatIsNotAMapListsItsKeys) {
  EXPECT_EQ(load_error(kMinimalConfig + "loop: 5\n"),
            "test.yaml:9: loop: expected a map of keys (got '5'; allowed keys: mode, "
            "max_duration_s, lock_memory, pin_threads)");
}

TEST(ConfigErrors, MissingRequiredKeyIsNamed) {
  const std::string without_backend = kMinimalConfig.substr(kMinimalConfig.find("threads"));
  EXPECT_EQ(load_error(without_backend),
            "test.yaml: backend: missing required key (allowed replay|sim|hardware)");
  EXPECT_TRUE(contains_all(load_error("backend: sim\n"),
                           {"test.yaml: threads: missing required key", "acquisition"}));
}

TEST(ConfigErrors, OutOfRangeNumberShowsValueAndRange) {
  EXPECT_EQ(load_error(kMinimalConfig + "sensors:\n  camera:\n    rate_hz: 500\n"),
            "test.yaml:11: sensors.camera.rate_hz: out of range (got '500'; allowed (0, 240])");
  EXPECT_EQ(load_error(kMinimalConfig + "sensors:\n  camera:\n    rate_hz: 0\n"),
            "test.yaml:11: sensors.camera.rate_hz: out of range (got '0'; allowed (0, 240])");
  EXPECT_EQ(load_error(kMinimalConfig + "sensors:\n  lidar:\n    max_points: 5000000\n"),
            "test.yaml:11: sensors.lidar.max_points: out of range (got '5000000'; allowed "
            "[1000, 2000000])");
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "capacity: {stereo_frame_pool: 1}\n"),
                           {"test.yaml:9: capacity.stereo_frame_pool: out of range", "[2, 64]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "sim: {seed: 99999999999999999999}\n"),
                           {"sim.seed: out of range", "[0, 2147483647]"}));
}

TEST(ConfigErrors, UnknownChoiceListsTheChoices) {
  EXPECT_EQ(
      load_error("backend: simulator\n" + kMinimalConfig.substr(kMinimalConfig.find("threads"))),
      "test.yaml:1: backend: unknown choice (got 'simulator'; allowed replay|sim|hardware)");
  EXPECT_EQ(load_error(kMinimalConfig + "loop: {mode: fast}\n"),
            "test.yaml:9: loop.mode: unknown choice (got 'fast'; allowed lockstep|realtime)");
}

TEST(ConfigErrors, FlagMustBeTrueOrFalse) {
  EXPECT_EQ(
      load_error(kMinimalConfig + "loop: {lock_memory: maybe}\n"),
      "test.yaml:9: loop.lock_memory: expected true or false (got 'maybe'; allowed true|false)");
}

TEST(ConfigErrors, TransformNeedsExactlyThreeNumbersInRange) {
  const std::string camera = kMinimalConfig + "sensors:\n  camera:\n    T_body_camera:\n";
  EXPECT_TRUE(contains_all(load_error(camera + "      xyz_m: [1, 2]\n"),
                           {"test.yaml:12: sensors.camera.T_body_camera.xyz_m: expected a sequence "
                            "of exactly 3 numbers (got '[1, 2]'",
                            "[-100, 100]"}));
  EXPECT_TRUE(contains_all(
      load_error(camera + "      rpy_deg: [0, up, 0]\n"),
      {"sensors.camera.T_body_camera.rpy_deg[1]: expected a number", "got 'up'", "[-90, 90]"}));
  EXPECT_EQ(load_error(camera + "      rpy_deg: [0, 95, 0]\n"),
            "test.yaml:12: sensors.camera.T_body_camera.rpy_deg[1]: out of range (got '95'; "
            "allowed [-90, 90])");
}

TEST(ConfigErrors, InitialPosesRangeOverTheWholeDeckAndNoFurther) {
  // A parking spot may lie 120 m aft of a deck frame at the waist, beyond any mount's range.
  const ServiceConfig cfg = load_minimal_with("fusion:\n  initial_pose: {xyz_m: [-120, 18, 0]}\n");
  EXPECT_EQ(cfg.fusion.initial_pose.xyz_m[0], -120.0);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  initial_pose: {xyz_m: [-1200, 0, 0]}\n"),
                           {"fusion.initial_pose.xyz_m[0]: out of range", "[-1000, 1000]"}));
}

TEST(ConfigErrors, LidarMaxRangeMustExceedMinRange) {
  EXPECT_EQ(load_error(kMinimalConfig + "sensors:\n  lidar: {min_range_m: 5, max_range_m: 5}\n"),
            "test.yaml:10: sensors.lidar.max_range_m: must be above min_range_m and at most 1000 "
            "(got '5'; allowed (5, 1000])");
}

TEST(ConfigErrors, LidarUnobservedEigenvalueMayNotExceedTheDegenerateOne) {
  EXPECT_TRUE(contains_all(
      load_error(kMinimalConfig +
                 "lidar_odometry: {degenerate_eigenvalue: 1.5, unobserved_eigenvalue: 2}\n"),
      {"lidar_odometry.unobserved_eigenvalue: must not exceed degenerate_eigenvalue",
       "(got '2'; allowed (0, 1.5])"}));
  EXPECT_EQ(ServiceConfig{}.lidar_odometry.unobserved_eigenvalue,
            ServiceConfig{}.lidar_odometry.degenerate_eigenvalue);
  // Unset, it follows degenerate_eigenvalue.
  EXPECT_EQ(load_minimal_with("lidar_odometry: {degenerate_eigenvalue: 1.5}\n")
                .lidar_odometry.unobserved_eigenvalue,
            1.5);
}

TEST(ConfigErrors, ReplayNeedsSequenceDirAndSaysHowToPassIt) {
  const std::string replay =
      "backend: replay\n" + kMinimalConfig.substr(kMinimalConfig.find("threads"));
  EXPECT_EQ(load_error(replay),
            "test.yaml: replay.sequence_dir: required when backend is replay: pass --set "
            "replay.sequence_dir=PATH (allowed a KITTI odometry sequence directory)");
  EXPECT_TRUE(contains_all(load_error(replay + "replay: {sequence_dir: \"\"}\n"),
                           {"test.yaml:9: replay.sequence_dir: required when backend is replay",
                            "--set replay.sequence_dir=PATH"}));
}

TEST(ConfigErrors, AtLeastOneOdometrySensorMustBeEnabled) {
  EXPECT_TRUE(
      contains_all(load_error(kMinimalConfig +
                              "sensors:\n  camera: {enabled: false}\n  lidar: {enabled: false}\n"),
                   {"test.yaml:9: sensors: no camera or lidar enabled"}));
}

TEST(ConfigErrors, DuplicateKeyInOneFileIsRejected) {
  EXPECT_EQ(load_error(kMinimalConfig + "loop: {mode: lockstep}\nloop: {mode: realtime}\n"),
            "test.yaml:10: loop: duplicate key, first given on line 9 (allowed each key once)");
}

TEST(ConfigFusion, DeckContactIsReadAndRangeChecked) {
  const ServiceConfig defaults = load_config_from_string(kMinimalConfig, "test.yaml", {});
  EXPECT_TRUE(defaults.fusion.deck_contact.enabled);
  const ServiceConfig cfg = load_config_from_string(
      kMinimalConfig + "fusion:\n  deck_contact: {enabled: false, sigma_height_m: 0.2, sigma_tilt_deg: 2}\n",
      "test.yaml", {});
  EXPECT_FALSE(cfg.fusion.deck_contact.enabled);
  EXPECT_EQ(cfg.fusion.deck_contact.sigma_height_m, 0.2);
  EXPECT_EQ(cfg.fusion.deck_contact.sigma_tilt_deg, 2.0);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  deck_contact: {sigma_tilt_deg: 0}\n"),
                           {"fusion.deck_contact.sigma_tilt_deg: out of range", "got '0'", "(0, 90]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  deck_contact: {sigma_height: 1}\n"),
                           {"fusion.deck_contact", "sigma_height"}));
}

TEST(ConfigFusion, DisagreementWindowIsReadAndBoundedByItsStorage) {
  EXPECT_EQ(load_config_from_string(kMinimalConfig, "test.yaml", {}).fusion.disagreement_window_intervals, 10);
  EXPECT_EQ(load_minimal_with("fusion:\n  disagreement_window_intervals: 0\n").fusion.disagreement_window_intervals, 0);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  disagreement_window_intervals: 33\n"),
                           {"fusion.disagreement_window_intervals: out of range", "got '33'", "[0, 32]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  disagreement_window_intervals: 2.5\n"),
                           {"fusion.disagreement_window_intervals", "2.5"}));
}

TEST(ConfigFusion, ReportedWalkScalesAreReadApartAndRangeChecked) {
  const FusionTaskConfig defaults = load_config_from_string(kMinimalConfig, "test.yaml", {}).fusion;
  EXPECT_DOUBLE_EQ(defaults.lidar_error.reported_walk_scale, 4.0);
  EXPECT_DOUBLE_EQ(defaults.lidar_error.reported_rotation_walk_scale, 1.0);
  EXPECT_DOUBLE_EQ(defaults.visual_error.reported_rotation_walk_scale, 0.2);
  const FusionTaskConfig set =
      load_minimal_with(
          "fusion:\n  lidar_error: {reported_walk_scale: 3, reported_rotation_walk_scale: 2}\n")
          .fusion;
  EXPECT_DOUBLE_EQ(set.lidar_error.reported_walk_scale, 3.0);
  EXPECT_DOUBLE_EQ(set.lidar_error.reported_rotation_walk_scale, 2.0);
  EXPECT_DOUBLE_EQ(set.visual_error.reported_rotation_walk_scale, 0.2);
  EXPECT_TRUE(contains_all(
      load_error(kMinimalConfig + "fusion:\n  visual_error: {reported_rotation_walk_scale: 0}\n"),
      {"fusion.visual_error.reported_rotation_walk_scale: out of range", "got '0'"}));
}

TEST(ConfigFusion, GyroArbiterKeysAreReadAndRangeChecked) {
  const FusionTaskConfig defaults = load_config_from_string(kMinimalConfig, "test.yaml", {}).fusion;
  EXPECT_TRUE(defaults.gyro_arbiter);
  EXPECT_TRUE(defaults.camera_mount_step);
  EXPECT_DOUBLE_EQ(defaults.gyro_rate_error_horizontal_deg_s, 2.0);
  EXPECT_DOUBLE_EQ(defaults.gyro_rate_error_vertical_deg_s, 0.3);
  EXPECT_TRUE(defaults.gyro_factor);
  EXPECT_DOUBLE_EQ(defaults.gyro_factor_rate_error_vertical_deg_s, 0.6);
  const FusionTaskConfig set = load_minimal_with(
      "fusion:\n  gyro_arbiter: false\n  camera_mount_step: false\n  gyro_rate_error_horizontal_deg_s: 5\n"
      "  gyro_rate_error_vertical_deg_s: 1\n  gyro_factor: false\n  gyro_factor_rate_error_vertical_deg_s: 0.5\n").fusion;
  EXPECT_FALSE(set.gyro_arbiter);
  EXPECT_FALSE(set.camera_mount_step);
  EXPECT_FALSE(set.gyro_factor);
  EXPECT_DOUBLE_EQ(set.gyro_factor_rate_error_vertical_deg_s, 0.5);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  gyro_factor_rate_error_vertical_deg_s: 91\n"),
                           {"fusion.gyro_factor_rate_error_vertical_deg_s: out of range", "got '91'", "(0, 90]"}));
  EXPECT_DOUBLE_EQ(set.gyro_rate_error_horizontal_deg_s, 5.0);
  EXPECT_DOUBLE_EQ(set.gyro_rate_error_vertical_deg_s, 1.0);
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  gyro_rate_error_vertical_deg_s: 0\n"),
                           {"fusion.gyro_rate_error_vertical_deg_s: out of range", "got '0'", "(0, 90]"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig + "fusion:\n  gyro_rate_error_horizontal_deg_s: -2\n"),
                           {"fusion.gyro_rate_error_horizontal_deg_s: out of range", "got '-2'"}));
}

}  // namespace
}  // namespace deckloc::app
