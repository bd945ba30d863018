// The forward-predicted stream (predicted.tum, CAN's can.pose_stream predicted) through a frozen
// camera: while the camera's frames cannot carry the latest node forward, the stream goes on with
// the fused nodes themselves, so a consumer of the output rate is never left without a pose.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

std::vector<double> stamps_of(const fs::path& tum) {
  std::vector<double> t;
  for (const est::TimedPose& p : read_tum_trajectory(tum.string())) t.push_back(p.t);
  return t;
}

// The rows of predicted_uncertainty.csv as (stamp, camera_used).
std::vector<std::pair<double, int>> camera_used_of(const fs::path& csv) {
  std::vector<std::pair<double, int>> rows;
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos;
         start = comma + 1) {
      fields.push_back(line.substr(start, comma - start));
    }
    fields.push_back(line.substr(start));
    rows.emplace_back(std::stod(fields.at(0)), std::stoi(fields.at(6)));
  }
  return rows;
}

TEST(ServicePredictedStream, GoesOnWithTheFusedNodesWhileTheCameraIsFrozen) {
  test::TempDir dir;
  const fs::path out = dir / "run";
  const test::CliResult r =
      test::run_deckloc("run --config " DECKLOC_SOURCE_DIR
                        "/config/scenarios/nominal.yaml --set sim.duration_s=4"
                        " --set sim.camera_scale=0.5 --set \"sim.faults=[{kind: camera_freeze, "
                        "start_s: 1.5, duration_s: 1.5}]\""
                        " --out " +
                        out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<double> predicted = stamps_of(out / "predicted.tum");
  const std::vector<double> fused = stamps_of(out / "fused.tum");
  ASSERT_GT(predicted.size(), 20u);
  // Never a gap of more than a lidar period (plus a camera frame's slack) from the first pose on.
  double widest = 0;
  for (std::size_t i = 1; i < predicted.size(); ++i)
    widest = std::max(widest, predicted[i] - predicted[i - 1]);
  EXPECT_LE(widest, 0.1 + 1.0 / 30 + 1e-6);
  // During the freeze the stream is the fused nodes, resting on the lidar alone.
  const std::vector<std::pair<double, int>> rows =
      camera_used_of(out / "predicted_uncertainty.csv");
  ASSERT_EQ(rows.size(), predicted.size());
  int nodes_in_freeze = 0;
  for (const auto& [t, camera_used] : rows) {
    if (t < 1.8 || t > 2.9) continue;  // inside the freeze, after fusion saw it
    EXPECT_EQ(camera_used, 0) << t;
    const bool is_node = std::any_of(fused.begin(), fused.end(),
                                     [t = t](double f) { return std::abs(f - t) < 1e-6; });
    EXPECT_TRUE(is_node) << t;
    ++nodes_in_freeze;
  }
  EXPECT_GE(nodes_in_freeze, 9);
  // Before and after it, carried forward by the camera at the output rate (50 Hz: more poses than
  // nodes).
  std::size_t before = 0;
  for (double t : predicted) before += t < 1.4;
  EXPECT_GT(before, 30u);
}

}  // namespace
}  // namespace deckloc::app
