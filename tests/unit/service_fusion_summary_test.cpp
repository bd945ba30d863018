// The fusion's account of a run in metrics.json and the printed summary: its counters and, per
// sensor, the nodes of each verdict. On a rig without a camera whose lidar drops out for half a
// second, which also shows the fused output going on after the gap (it used to stop there: the
// node after the gap waited for visual frames that never come), and the uncertainty it reports
// with each pose.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

// Two seconds of nominal, the lidar out from 0.8 s to 1.3 s, no camera.
const std::string kShort = " --set sim.duration_s=2 --set sim.camera_scale=0.1 --set sensors.camera.enabled=false";

fs::path write_dropout_config(const test::TempDir& dir) {
  const fs::path path = dir / "lidar_dropout_no_camera.yaml";
  std::ofstream f(path);
  f << "include: " << DECKLOC_SOURCE_DIR << "/config/scenarios/nominal.yaml\n"
    << "sim:\n  faults:\n    - {kind: lidar_dropout, start_s: 0.8, duration_s: 0.5}\n";
  return path;
}

std::vector<double> fused_stamps(const fs::path& file) {
  std::vector<double> stamps;
  std::ifstream f(file);
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && line[0] != '#') stamps.push_back(std::stod(line));
  }
  return stamps;
}

std::uint64_t count_of(const YAML::Node& verdicts, const char* key) {
  return verdicts[key] ? verdicts[key].as<std::uint64_t>() : 0;
}

TEST(ServiceFusionSummary, MetricsCountTheNodesAndEachSensorsVerdictsAndTheOutputCrossesTheGap) {
  test::TempDir dir;
  const fs::path out = dir / "run";
  const test::CliResult r =
      test::run_deckloc("run --config " + write_dropout_config(dir).string() + kShort + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<double> stamps = fused_stamps(out / "fused.tum");
  ASSERT_FALSE(stamps.empty());
  // Sweeps at 0.0 ... 0.7 s and 1.3 ... 1.9 s: a node at each but the first (where the graph
  // starts), the one at 1.3 s spanning the gap.
  EXPECT_NEAR(stamps.back(), 1.9, 1e-6);
  EXPECT_EQ(stamps.size(), 14u);

  const YAML::Node fusion = YAML::LoadFile((out / "metrics.json").string())["fusion"];  // JSON is YAML
  ASSERT_TRUE(fusion) << "metrics.json has no fusion section";
  EXPECT_EQ(fusion["nodes"].as<std::uint64_t>(), stamps.size());
  EXPECT_EQ(fusion["coasted_nodes"].as<std::uint64_t>(), 0u);
  EXPECT_EQ(fusion["pending_overflow"].as<std::uint64_t>(), 0u);
  EXPECT_EQ(fusion["gyro_factors"].as<std::uint64_t>(), stamps.size());
  const YAML::Node camera = fusion["sensors"]["camera"], lidar = fusion["sensors"]["lidar"];
  EXPECT_EQ(count_of(camera["verdict_nodes"], "no_data"), stamps.size());
  EXPECT_EQ(camera["excluded_nodes"].as<std::uint64_t>(), stamps.size());
  EXPECT_EQ(count_of(lidar["verdict_nodes"], "used"), stamps.size());
  EXPECT_EQ(lidar["excluded_nodes"].as<std::uint64_t>(), 0u);
  EXPECT_NE(r.out.find("fusion: " + std::to_string(stamps.size()) + " nodes (0 coasted)"), std::string::npos) << r.out;

  // Each fused pose's uncertainty beside it (fused_uncertainty.csv): the same stamps, resting on
  // the lidar alone, and wider after the gap than before it (one lidar motion over 0.6 s).
  const std::vector<est::ReportedPoseUncertainty> u =
      read_pose_uncertainty_csv((out / "fused_uncertainty.csv").string());
  ASSERT_EQ(u.size(), stamps.size());
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(u[i].t, stamps[i], 1e-9) << i;
  std::ifstream rows(out / "fused_uncertainty.csv");
  std::string row;
  std::getline(rows, row);  // the header
  while (std::getline(rows, row)) EXPECT_EQ(row.substr(row.size() - 6), ",0,1,0") << row;
  const std::size_t before = 6, after = 7;  // the nodes at 0.7 s and 1.3 s
  ASSERT_NEAR(u[after].t, 1.3, 1e-6);
  EXPECT_GT(u[after].horizontal_covariance.trace(), u[before].horizontal_covariance.trace());
  // And judged against the truth in metrics.json and the summary.
  const YAML::Node consistency = YAML::LoadFile(
      (out / "metrics.json").string())["accuracy"]["fused.tum"]["covariance_consistency"];
  ASSERT_TRUE(consistency) << "metrics.json has no covariance_consistency for fused.tum";
  EXPECT_EQ(consistency["samples"].as<std::size_t>(), stamps.size());
  EXPECT_GT(consistency["mean_horizontal_nees"].as<double>(), 0.0);
  EXPECT_NE(r.out.find("its uncertainty: horizontal NEES"), std::string::npos) << r.out;
}

TEST(ServiceFusionSummary, WithoutFusionThereIsNoFusionSection) {
  test::TempDir dir;
  const fs::path out = dir / "run";
  const test::CliResult r = test::run_deckloc("run --config " + write_dropout_config(dir).string() + kShort +
                                              " --set fusion.enabled=false --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(YAML::LoadFile((out / "metrics.json").string())["fusion"]);
  EXPECT_EQ(r.out.find("fusion: "), std::string::npos);
}

}  // namespace
}  // namespace deckloc::app
