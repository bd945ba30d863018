// The CAN output's account of a run in metrics.json and the printed summary. The interface named
// here does not exist (on a kernel with or without SocketCAN), so nothing reaches a bus: every
// frame waits in the driver's queue until its deadline and is counted as dropped, never lost
// silently, and the run goes on.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "cli_runner.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

TEST(ServiceCanSummary, MetricsCountThePosesPublishedAndTheFramesTheBusNeverTook) {
  test::TempDir dir;
  const fs::path out = dir / "run";
  const test::CliResult r =
      test::run_deckloc("run --config " DECKLOC_SOURCE_DIR
                        "/config/scenarios/nominal.yaml --set sim.duration_s=1.5"
                        " --set sensors.camera.enabled=false --set can.enabled=true --set "
                        "can.interface=dlnone0 --out " +
                        out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const YAML::Node can = YAML::LoadFile((out / "metrics.json").string())["can"];  // JSON is YAML
  ASSERT_TRUE(can) << "metrics.json has no can section";
  // The fused stream (the default) at the lidar's 10 Hz, the configured pose rate.
  EXPECT_EQ(can["poses_published"].as<std::size_t>(),
            read_tum_trajectory((out / "fused.tum").string()).size());
  EXPECT_GT(can["poses_published"].as<std::size_t>(), 0u);
  EXPECT_EQ(can["poses_withheld_by_mode"].as<std::uint64_t>(), 0u);
  EXPECT_EQ(can["poses_rate_limited"].as<std::uint64_t>(), 0u);
  EXPECT_EQ(can["frames_sent"].as<std::uint64_t>(), 0u);
  EXPECT_GT(can["frames_queued"].as<std::uint64_t>(), 0u);
  EXPECT_GT(can["tx_dropped"].as<std::uint64_t>(), 0u);
  EXPECT_NE(r.out.find("  can: " + std::to_string(can["poses_published"].as<std::size_t>()) +
                       " poses published"),
            std::string::npos)
      << r.out;
}

TEST(ServiceCanSummary, WithoutCanThereIsNoCanSection) {
  test::TempDir dir;
  const fs::path out = dir / "run";
  const test::CliResult r =
      test::run_deckloc("run --config " DECKLOC_SOURCE_DIR
                        "/config/scenarios/nominal.yaml --set sim.duration_s=0.5"
                        " --set sensors.camera.enabled=false --out " +
                        out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(YAML::LoadFile((out / "metrics.json").string())["can"]);
  EXPECT_EQ(r.out.find("  can: "), std::string::npos);
}

}  // namespace
}  // namespace deckloc::app
