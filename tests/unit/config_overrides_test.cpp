// --set key.path=value: applied to the YAML tree before validation, so overridden values pass the
// same checks as values in the file, and a key the schema does not have is rejected.
#include <gtest/gtest.h>

#include "tests/unit/config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::kMinimalConfig;
using config_test::load_error;

ServiceConfig load_with(const std::vector<std::string>& overrides, const std::string& extra = "") {
  return load_config_from_string(kMinimalConfig + extra, config_test::kTestSource, overrides);
}

TEST(ConfigOverrides, ValueIsApplied) {
  const ServiceConfig cfg = load_with({"sensors.camera.rate_hz=15", "loop.mode=realtime"},
                                      "sensors:\n  camera: {rate_hz: 30, max_width: 800}\n");
  EXPECT_EQ(cfg.sensors.camera.rate_hz, 15);
  EXPECT_EQ(cfg.sensors.camera.max_width, 800);  // the rest of the section stays
  EXPECT_EQ(cfg.loop.mode, LoopMode::kRealTime);
}

TEST(ConfigOverrides, CreatesSectionsTheFileDoesNotHave) {
  const ServiceConfig cfg =
      load_with({"backend=replay", "replay.sequence_dir=/data/kitti/dataset/sequences/00"});
  EXPECT_EQ(cfg.backend, BackendKind::kReplay);
  EXPECT_EQ(cfg.replay.sequence_dir, "/data/kitti/dataset/sequences/00");
}

TEST(ConfigOverrides, ValueIsParsedAsYaml) {
  const ServiceConfig cfg =
      load_with({"sensors.lidar.T_body_lidar.rpy_deg=[1, 2.5, -3]",
                 "sensors.camera.T_body_camera={xyz_m: [0, 0, 1.2]}", "output.write_report=false",
                 "replay.sequence_dir=C:/seq 00"});
  EXPECT_EQ(cfg.sensors.lidar.T_body_lidar.rpy_deg, (std::array<double, 3>{1, 2.5, -3}));
  EXPECT_EQ(cfg.sensors.camera.T_body_camera.xyz_m, (std::array<double, 3>{0, 0, 1.2}));
  EXPECT_FALSE(cfg.output.write_report);
  EXPECT_EQ(cfg.replay.sequence_dir, "C:/seq 00");
}

TEST(ConfigOverrides, TableEntryByIndex) {
  const ServiceConfig cfg = load_with({"threads[2].priority=70", "threads[4].period_ms=500"});
  EXPECT_EQ(cfg.threads[2].name, "lidar_odometry");
  EXPECT_EQ(cfg.threads[2].priority, 70);
  EXPECT_EQ(cfg.threads[4].period_ms, 500);
  EXPECT_EQ(cfg.threads[4].trigger, TaskTrigger::kPeriodic);  // the rest of the entry stays
}

TEST(ConfigOverrides, LaterOverrideWins) {
  EXPECT_EQ(load_with({"sim.seed=3", "sim.seed=4"}).sim.seed, 4);
}

TEST(ConfigOverrides, KeyNotInTheSchemaIsRejectedLikeAnUnknownKey) {
  EXPECT_EQ(load_error(kMinimalConfig, {"sensors.camera.fps=30"}),
            "--set: sensors.camera.fps: unknown key (allowed keys: enabled, rate_hz, max_width, "
            "max_height, fx, fy, cx, cy, baseline_m, T_body_camera)");
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"gpu.enabled=true"}),
                           {"--set: gpu: unknown key (allowed keys: include, backend, loop"}));
}

TEST(ConfigOverrides, MalformedOverrideIsRejected) {
  EXPECT_EQ(load_error(kMinimalConfig, {"sensors.camera.rate_hz"}),
            "--set: malformed override, no '=' (got 'sensors.camera.rate_hz'; allowed "
            "key.path=value)");
  for (const std::string bad : {"=5", "a..b=1", "threads[x].cpu=1", "threads[1.cpu=1", ".a=1",
                                "a.=1", "a b=1", "threads[99999999999999999999999].cpu=1"}) {
    EXPECT_TRUE(
        contains_all(load_error(kMinimalConfig, {bad}), {"--set: bad key path", "threads[2]"}))
        << bad;
  }
}

TEST(ConfigOverrides, BadValueGoesThroughTheSameValidation) {
  EXPECT_EQ(load_error(kMinimalConfig, {"sensors.camera.rate_hz=500"}),
            "--set: sensors.camera.rate_hz: out of range (got '500'; allowed (0, 240])");
  EXPECT_EQ(load_error(kMinimalConfig, {"loop.mode=fast"}),
            "--set: loop.mode: unknown choice (got 'fast'; allowed lockstep|realtime)");
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"sensors.camera.T_body_camera.xyz_m=[1,2]"}),
                           {"--set: sensors.camera.T_body_camera.xyz_m: expected a sequence of "
                            "exactly 3 numbers (got '[1, 2]'"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"threads[3].period_ms=5"}),
                           {"--set: threads[3].period_ms: must be 0 for a queue-triggered task"}));
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"threads[4].name=fusion"}),
                           {"--set: threads[4].name: duplicate task, already in threads[3]"}));
}

TEST(ConfigOverrides, EmptySequenceDirStillFailsTheReplayCheck) {
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"backend=replay", "replay.sequence_dir="}),
                           {"--set: replay.sequence_dir: required when backend is replay"}));
}

TEST(ConfigOverrides, ValueThatIsNotYamlIsRejected) {
  EXPECT_TRUE(contains_all(
      load_error(kMinimalConfig, {"sensors.lidar.T_body_lidar.xyz_m=[1,2"}),
      {"--set: sensors.lidar.T_body_lidar.xyz_m: the value is not valid YAML", "got '[1,2'"}));
}

TEST(ConfigOverrides, PathThatCannotBeFollowedIsRejected) {
  EXPECT_EQ(load_error(kMinimalConfig, {"threads[6].cpu=1"}),
            "--set: threads[6]: no such entry (got 'threads[6].cpu=1'; allowed indices 0..5)");
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"backend.kind=sim"}),
                           {"--set: backend.kind: cannot set a key inside backend, which is a "
                            "single value"}));
  EXPECT_TRUE(
      contains_all(load_error(kMinimalConfig, {"loop[0]=1"}), {"--set: loop[0]: no such entry"}));
}

TEST(ConfigOverrides, IncludeCannotBeOverridden) {
  EXPECT_TRUE(contains_all(load_error(kMinimalConfig, {"include=other.yaml"}),
                           {"--set: include: cannot be overridden"}));
}

}  // namespace
}  // namespace deckloc::app
