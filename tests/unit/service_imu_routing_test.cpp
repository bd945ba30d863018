// Where the service sends the IMU samples: to the lidar odometry's task when its prediction takes
// them, and nowhere otherwise (the task is not woken at the IMU's rate to drop them). The sensor's
// health is reported either way. A short simulator run, read back from metrics.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "cli_runner.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/nominal.yaml";
// One second at a tenth of the resolution, camera off: 10 scans, 100 IMU samples.
const std::string kShort = " --set sim.duration_s=1 --set sim.camera_scale=0.1 --set sensors.camera.enabled=false";

struct ImuRouting {
  std::uint64_t pushed = 0;
  std::uint64_t lidar_activations = 0;
  bool imu_seen = false;  // health.csv's first-sample row for the IMU
};

ImuRouting run(const fs::path& out, const std::string& extra) {
  const test::CliResult r = test::run_deckloc("run --config " + kScenario + kShort + extra + " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  ImuRouting routing;
  const YAML::Node metrics = YAML::LoadFile((out / "metrics.json").string());  // JSON is YAML
  for (const YAML::Node& q : metrics["queues"]) {
    if (q["name"].as<std::string>() == "imu") routing.pushed = q["pushed"].as<std::uint64_t>();
  }
  for (const YAML::Node& t : metrics["tasks"]) {
    if (t["name"].as<std::string>() == "lidar_odometry") routing.lidar_activations = t["activations"].as<std::uint64_t>();
  }
  std::ifstream health(out / "health.csv");
  for (std::string line; std::getline(health, line);) {
    if (line.find(",imu,ok,") != std::string::npos) routing.imu_seen = true;
  }
  return routing;
}

TEST(ServiceImuRouting, TheSamplesGoToTheLidarOdometryOnlyWhenItsPredictionTakesThem) {
  test::TempDir dir;
  const ImuRouting aided = run(dir.path() / "aided", "");
  const ImuRouting plain = run(dir.path() / "plain", " --set lidar_odometry.imu_aided=false");
  EXPECT_EQ(aided.pushed, 101u);  // 0 .. 1.00 s at 100 Hz
  EXPECT_EQ(plain.pushed, 0u);
  EXPECT_TRUE(aided.imu_seen);
  EXPECT_TRUE(plain.imu_seen);
  // The scans are timed activations in both; the IMU's are untimed ones of the aided run only.
  EXPECT_GT(aided.lidar_activations, 0u);
  EXPECT_GT(plain.lidar_activations, 0u);
}

}  // namespace
}  // namespace deckloc::app
