// Every scenario in config/scenarios/ is a complete config: it loads, names itself, and its
// route is clear of the scene's objects (the simulator refuses it at start-up otherwise).
#include <gtest/gtest.h>

#include <filesystem>

#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(DECKLOC_SOURCE_DIR) / "config" / "scenarios")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SimScenarios, TheIssueListIsComplete) {
  std::vector<std::string> names;
  for (const auto& f : scenario_files()) names.push_back(f.stem().string());
  for (const char* required : {"nominal", "lidar_degenerate", "visual_degraded", "lidar_dropout",
                               "camera_freeze", "extrinsic_shift", "rough_sea"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
}

TEST(SimScenarios, EachLoadsAndItsRouteIsClear) {
  for (const auto& file : scenario_files()) {
    SCOPED_TRACE(file.string());
    const ServiceConfig cfg = load_config(file.string(), {"sim.camera_scale=0.1"});
    EXPECT_EQ(cfg.backend, BackendKind::kSim);
    EXPECT_EQ(cfg.sim.scenario_name, file.stem().string());
    std::unique_ptr<hal::Backend> backend = open_backend(cfg);  // checks the route
    const auto* sim = dynamic_cast<const sim::SimBackend*>(backend.get());
    ASSERT_NE(sim, nullptr);
    EXPECT_GE(sim->duration_s(), 90.0);   // the issue: a 90-120 s taxi
    EXPECT_LE(sim->duration_s(), 120.0);
  }
}

TEST(SimScenarios, TheExtrinsicShiftMovesTheTrueExtrinsic) {
  const ServiceConfig cfg = load_config(
      std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/extrinsic_shift.yaml", {"sim.camera_scale=0.1"});
  std::unique_ptr<hal::Backend> backend = open_backend(cfg);
  const auto& sim = dynamic_cast<const sim::SimBackend&>(*backend);
  const Eigen::Isometry3d before = sim::isometry_from_pose(sim.true_T_camera_lidar(from_seconds(44.0)));
  const Eigen::Isometry3d after = sim::isometry_from_pose(sim.true_T_camera_lidar(from_seconds(46.0)));
  // T_C'_L = step^-1 T_C_L, so the step itself is recovered as (T_C'_L T_C_L^-1)^-1.
  const Eigen::Isometry3d step = (after * before.inverse()).inverse();
  EXPECT_NEAR(step.translation().norm(), 0.05, 0.002);  // vibration adds well under a millimetre
  EXPECT_NEAR(Eigen::AngleAxisd(step.rotation()).angle() * 180.0 / M_PI, 1.98, 0.1);
}

}  // namespace
}  // namespace deckloc::app
