// The config files shipped in config/ load, say what their comments say, and to_yaml writes a
// config back so that loading it gives equal values.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "estimation/geometry/rigid_transform.hpp"
#include "tests/unit/config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::repo_file;
using config_test::same_values;

constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kRotationTolerance = 1e-12;
const std::string kSequenceOverride = "replay.sequence_dir=/data/kitti/sequences/00";

Eigen::Matrix3d rotation_of(const TransformConfig& transform) {
  return est::rotation_from_rpy(transform.rpy_deg[0] * kRadPerDeg,
                                transform.rpy_deg[1] * kRadPerDeg,
                                transform.rpy_deg[2] * kRadPerDeg);
}

// R_body_camera maps camera axes into the body frame: its columns are the camera's x, y, z axes
// seen from the body, its rows the body's x, y, z axes seen from the camera.
void expect_optical_frame_in_body_frame(const TransformConfig& T_body_camera) {
  const Eigen::Matrix3d R = rotation_of(T_body_camera);
  const Eigen::Vector3d camera_x = Eigen::Vector3d::UnitX();  // right
  const Eigen::Vector3d camera_y = Eigen::Vector3d::UnitY();  // down
  const Eigen::Vector3d camera_z = Eigen::Vector3d::UnitZ();  // forward
  EXPECT_TRUE((R.transpose() * Eigen::Vector3d::UnitX()).isApprox(camera_z, kRotationTolerance))
      << "body x must be camera z\n"
      << R;
  EXPECT_TRUE((R.transpose() * Eigen::Vector3d::UnitY()).isApprox(-camera_x, kRotationTolerance))
      << "body y must be -camera x\n"
      << R;
  EXPECT_TRUE((R.transpose() * Eigen::Vector3d::UnitZ()).isApprox(-camera_y, kRotationTolerance))
      << "body z must be -camera y\n"
      << R;
  // The same seen the other way: a point straight ahead of the camera is ahead of the body.
  EXPECT_TRUE((R * camera_z).isApprox(Eigen::Vector3d::UnitX(), kRotationTolerance));
}

TEST(ConfigRepoFiles, BaseLoadsOnceABackendIsChosen) {
  const ServiceConfig cfg = load_config(repo_file("config/base.yaml"), {"backend=sim"});
  ASSERT_EQ(cfg.threads.size(), 6u);
  const auto& t = cfg.threads;
  EXPECT_EQ(t[0].name, "acquisition");
  EXPECT_EQ(std::tie(t[0].cpu, t[0].priority, t[0].trigger),
            std::make_tuple(0, 60, TaskTrigger::kSensor));
  EXPECT_EQ(t[1].name, "visual_odometry");
  EXPECT_EQ(std::tie(t[1].cpu, t[1].priority, t[1].trigger),
            std::make_tuple(1, 50, TaskTrigger::kQueue));
  EXPECT_EQ(t[1].deadline_ms, 33);
  EXPECT_EQ(t[2].name, "lidar_odometry");
  EXPECT_EQ(std::tie(t[2].cpu, t[2].priority, t[2].trigger),
            std::make_tuple(0, 55, TaskTrigger::kQueue));
  EXPECT_EQ(t[2].deadline_ms, 100);
  EXPECT_EQ(t[3].name, "fusion");
  EXPECT_EQ(std::tie(t[3].cpu, t[3].priority, t[3].trigger),
            std::make_tuple(0, 58, TaskTrigger::kQueue));
  EXPECT_EQ(t[3].deadline_ms, 10);
  EXPECT_EQ(t[4].name, "calibration");
  EXPECT_EQ(std::tie(t[4].cpu, t[4].priority, t[4].trigger),
            std::make_tuple(1, 10, TaskTrigger::kPeriodic));
  EXPECT_EQ(t[4].period_ms, 1000);
  EXPECT_EQ(t[5].name, "output");
  EXPECT_EQ(std::tie(t[5].cpu, t[5].priority, t[5].trigger),
            std::make_tuple(1, 40, TaskTrigger::kPeriodic));
  EXPECT_EQ(t[5].period_ms, 20);
  EXPECT_DOUBLE_EQ(1000.0 / t[5].period_ms, cfg.output.pose_rate_hz);  // as the comment says
}

TEST(ConfigRepoFiles, BaseAloneNamesNoBackend) {
  EXPECT_TRUE(contains_all(config_test::file_load_error(repo_file("config/base.yaml")),
                           {"base.yaml: backend: missing required key"}));
}

TEST(ConfigRepoFiles, KittiLoadsWithASequenceDir) {
  const ServiceConfig cfg = load_config(repo_file("config/kitti.yaml"), {kSequenceOverride});
  EXPECT_EQ(cfg.backend, BackendKind::kReplay);
  EXPECT_EQ(cfg.replay.sequence_dir, "/data/kitti/sequences/00");
  EXPECT_EQ(cfg.sensors.camera.max_width, 1600);
  EXPECT_EQ(cfg.sensors.camera.max_height, 600);
  EXPECT_EQ(cfg.sensors.camera.rate_hz, 10);
  EXPECT_EQ(cfg.sensors.lidar.beams, 64);
  EXPECT_EQ(cfg.sensors.lidar.max_points, 150000);
  EXPECT_EQ(cfg.sensors.lidar.rate_hz, 10);
  EXPECT_FALSE(cfg.sensors.imu.enabled);
  EXPECT_EQ(cfg.sensors.lidar.T_body_lidar.xyz_m, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(cfg.sensors.lidar.T_body_lidar.rpy_deg, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(cfg.threads.size(), 6u);  // from base.yaml
}

TEST(ConfigRepoFiles, KittiWithoutSequenceDirSaysToPassIt) {
  EXPECT_TRUE(contains_all(config_test::file_load_error(repo_file("config/kitti.yaml")),
                           {"kitti.yaml", "replay.sequence_dir: required when backend is replay",
                            "--set replay.sequence_dir=PATH"}));
}

TEST(ConfigRepoFiles, KittiCameraRotationTurnsTheOpticalFrameIntoTheBodyFrame) {
  const ServiceConfig cfg = load_config(repo_file("config/kitti.yaml"), {kSequenceOverride});
  EXPECT_EQ(cfg.sensors.camera.T_body_camera.rpy_deg, (std::array<double, 3>{-90, 0, -90}));
  expect_optical_frame_in_body_frame(cfg.sensors.camera.T_body_camera);
}

TEST(ConfigRepoFiles, SyntheticLoadsWithItsOwnSequence) {
  const ServiceConfig cfg = load_config(repo_file("config/synthetic.yaml"), {});
  EXPECT_EQ(cfg.backend, BackendKind::kReplay);
  EXPECT_EQ(cfg.replay.sequence_dir, "out/synthetic_sequence");
  EXPECT_EQ(cfg.sensors.camera.max_width, 640);
  EXPECT_EQ(cfg.sensors.camera.max_height, 480);
  EXPECT_EQ(cfg.sensors.camera.rate_hz, 10);
  EXPECT_EQ(cfg.sensors.lidar.beams, 16);
  EXPECT_EQ(cfg.sensors.lidar.max_points, 40000);
  EXPECT_EQ(cfg.sensors.lidar.rate_hz, 10);
  // Its mounts are the generator's, pitched down: ServiceDemoConfig checks them against it.
}

TEST(ConfigRoundTrip, RepoConfigsWriteBackToEqualValues) {
  const std::vector<ServiceConfig> configs = {
      load_config(repo_file("config/base.yaml"), {"backend=hardware"}),
      load_config(repo_file("config/kitti.yaml"), {kSequenceOverride}),
      load_config(repo_file("config/synthetic.yaml"), {})};
  for (const ServiceConfig& cfg : configs) {
    const std::string yaml = to_yaml(cfg);
    const ServiceConfig reloaded = load_config_from_string(yaml, cfg.source_file, {});
    EXPECT_TRUE(same_values(cfg, reloaded)) << yaml;
    EXPECT_EQ(to_yaml(reloaded), yaml);  // a fixed point: nothing left to normalise
  }
}

TEST(ConfigRoundTrip, AwkwardValuesSurviveExactly) {
  const ServiceConfig cfg = load_config(
      repo_file("config/synthetic.yaml"),
      {"replay.sequence_dir=\"123\"", "replay.ground_truth_file='/gt: \"quoted\" #hash'",
       "sim.scenario_name=\"true\"", "sensors.camera.fx=718.8560000000001",
       "sensors.camera.T_body_camera.xyz_m=[0.1, -1e-7, 3.0000000000000004]",
       "sensors.lidar.min_range_m=0.3", "loop.max_duration_s=86400", "replay.playback_speed=0.001",
       "loop.mode=realtime", "output.write_groundtruth=false", "threads[0].cpu=-1"});
  EXPECT_EQ(cfg.replay.sequence_dir, "123");
  EXPECT_EQ(cfg.sim.scenario_name, "true");
  const ServiceConfig reloaded = load_config_from_string(to_yaml(cfg), "written.yaml", {});
  EXPECT_TRUE(same_values(cfg, reloaded)) << to_yaml(cfg);
  EXPECT_EQ(reloaded.replay.ground_truth_file, "/gt: \"quoted\" #hash");
  EXPECT_EQ(reloaded.sensors.camera.fx, 718.8560000000001);
  EXPECT_EQ(reloaded.sensors.camera.T_body_camera.xyz_m[2], 3.0000000000000004);
}

TEST(ConfigRoundTrip, OutputNamesItsSourceAndIsStable) {
  const ServiceConfig cfg = load_config(repo_file("config/synthetic.yaml"), {});
  const std::string yaml = to_yaml(cfg);
  EXPECT_TRUE(
      contains_all(yaml, {"# Read from: " + repo_file("config/synthetic.yaml"), "backend: replay",
                          "T_body_camera: {xyz_m: [0.5, 0, 1.5], rpy_deg: [-95, 0, -90]}",
                          "- {name: \"acquisition\", cpu: 0, priority: 60, trigger: sensor"}));
  EXPECT_EQ(yaml.find("source_file"), std::string::npos);  // where it came from is no YAML key
}

}  // namespace
}  // namespace deckloc::app
