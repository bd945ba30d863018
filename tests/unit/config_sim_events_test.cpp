// The simulator's scheduled events in the config: read with the same checks as every key.
#include <gtest/gtest.h>

#include "firmware_app/config/config_loader.hpp"

namespace deckloc::app {
namespace {

const std::string kScenario = std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/nominal.yaml";

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    load_config(kScenario, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigSimEvents, FaultsAndShiftsAreRead) {
  const ServiceConfig cfg = load_config(
      kScenario, {"sim.faults=[{kind: lighting, start_s: 3, duration_s: 2, lighting: fog}]",
                  "sim.mount_shifts=[{sensor: lidar, start_s: 4, xyz_m: [0.01, 0, 0]}]"});
  ASSERT_EQ(cfg.sim.faults.size(), 1u);
  EXPECT_EQ(cfg.sim.faults[0].kind, SimFaultKindConfig::kLighting);
  EXPECT_EQ(cfg.sim.faults[0].lighting, LightingKind::kFog);
  ASSERT_EQ(cfg.sim.mount_shifts.size(), 1u);
  EXPECT_EQ(cfg.sim.mount_shifts[0].sensor, MountedSensor::kLidar);
  EXPECT_DOUBLE_EQ(cfg.sim.mount_shifts[0].ramp_s, 0.2);  // documented default
  EXPECT_DOUBLE_EQ(cfg.sim.mount_shifts[0].step.xyz_m[0], 0.01);
}

TEST(ConfigSimEvents, BadEntriesNameTheirKeyPath) {
  const std::string kind = error_of({"sim.faults=[{kind: meteor, start_s: 1, duration_s: 1}]"});
  EXPECT_NE(kind.find("sim.faults[0].kind"), std::string::npos) << kind;
  EXPECT_NE(kind.find("meteor"), std::string::npos) << kind;
  EXPECT_NE(kind.find("lidar_dropout"), std::string::npos) << kind;  // the allowed names
  const std::string missing = error_of({"sim.faults=[{kind: lidar_dropout, start_s: 1}]"});
  EXPECT_NE(missing.find("sim.faults[0].duration_s"), std::string::npos) << missing;
  const std::string big = error_of({"sim.mount_shifts=[{sensor: camera, start_s: 1, rpy_deg: [0, 45, 0]}]"});
  EXPECT_NE(big.find("sim.mount_shifts[0].rpy_deg[1]"), std::string::npos) << big;
  const std::string route = error_of({"sim.route=[[0, 0, 2]]"});
  EXPECT_NE(route.find("sim.route"), std::string::npos) << route;
}

}  // namespace
}  // namespace deckloc::app
