// `include:` deep-merges a base file under the including one; cycles and missing files are named.
// Also the whole-file problems: unreadable files, YAML syntax errors with file and line.
#include <gtest/gtest.h>

#include "tests/unit/config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::file_load_error;
using config_test::kMinimalConfig;
using config_test::TempConfigDir;

const std::string kBase = kMinimalConfig +
                          "loop: {mode: realtime, max_duration_s: 5}\n"  // line 9
                          "sensors:\n"
                          "  camera: {rate_hz: 20, max_width: 800}\n"
                          "  lidar: {beams: 16}\n";

TEST(ConfigInclude, IncludingFileOverridesTheBaseKeyByKey) {
  const TempConfigDir dir("merge");
  dir.write("base.yaml", kBase);
  const std::string top = dir.write("top.yaml",
                                    "include: base.yaml\n"
                                    "loop: {max_duration_s: 7}\n"
                                    "sensors:\n"
                                    "  camera: {rate_hz: 10}\n"
                                    "output: {pose_rate_hz: 25}\n");
  const ServiceConfig cfg = load_config(top, {});
  EXPECT_EQ(cfg.source_file, top);
  EXPECT_EQ(cfg.loop.mode, LoopMode::kRealTime);  // from the base
  EXPECT_EQ(cfg.loop.max_duration_s, 7);          // overridden
  EXPECT_EQ(cfg.sensors.camera.rate_hz, 10);      // overridden, two levels down
  EXPECT_EQ(cfg.sensors.camera.max_width, 800);   // its sibling kept
  EXPECT_EQ(cfg.sensors.lidar.beams, 16);         // a whole section kept
  EXPECT_EQ(cfg.output.pose_rate_hz, 25);         // a section only the top has
  EXPECT_EQ(cfg.threads.size(), task_names().size());
}

TEST(ConfigInclude, SequencesReplaceTheBaseWhole) {
  const TempConfigDir dir("replace");
  dir.write("base.yaml", kBase);
  const std::string top = dir.write("top.yaml",
                                    "include: base.yaml\n"
                                    "threads:\n"
                                    "  - {name: acquisition, trigger: sensor}\n"
                                    "  - {name: visual_odometry, trigger: queue}\n"
                                    "  - {name: lidar_odometry, trigger: queue}\n"
                                    "  - {name: fusion, trigger: queue}\n"
                                    "  - {name: calibration, trigger: periodic, period_ms: 2000}\n"
                                    "  - {name: output, trigger: periodic, period_ms: 10}\n");
  const ServiceConfig cfg = load_config(top, {});
  ASSERT_EQ(cfg.threads.size(), 6u);
  EXPECT_EQ(cfg.threads[0].priority, 0);  // not merged with the base's priority 60
  EXPECT_EQ(cfg.threads[4].period_ms, 2000);
}

TEST(ConfigInclude, NestedIncludesApplyInOrderAndResolveRelativeToEachFile) {
  const TempConfigDir dir("nested");
  dir.write("shared/base.yaml", kBase);
  dir.write("shared/deck.yaml",
            "include: base.yaml\nsim: {seed: 7, duration_s: 60}\nloop: {mode: lockstep}\n");
  const std::string top =
      dir.write("scenarios/run.yaml", "include: ../shared/deck.yaml\nsim: {seed: 9}\n");
  const ServiceConfig cfg = load_config(top, {"sim.duration_s=30"});
  EXPECT_EQ(cfg.sim.seed, 9);                     // top over middle
  EXPECT_EQ(cfg.sim.duration_s, 30);              // --set over every file
  EXPECT_EQ(cfg.loop.mode, LoopMode::kLockStep);  // middle over base
  EXPECT_EQ(cfg.loop.max_duration_s, 5);          // base
}

// A scenario names its scene relative to itself; a file that includes the scenario from another
// folder must not change where the scene is found. A --set path is relative to the working
// directory, as on any command line.
TEST(ConfigInclude, RelativeSceneFileIsRelativeToTheFileThatNamesIt) {
  const TempConfigDir dir("scene");
  dir.write("scenarios/deck.yaml", kBase + "sim: {scene_file: ../scenes/deck_scene.yaml}\n");
  const std::string top = dir.write("demo.yaml", "include: scenarios/deck.yaml\nsim: {seed: 3}\n");
  const ServiceConfig cfg = load_config(top, {});
  EXPECT_EQ(std::filesystem::path(cfg.sim.scene_file),
            (std::filesystem::path(dir.path()) / "scenes/deck_scene.yaml").lexically_normal());
  EXPECT_EQ(load_config(top, {"sim.scene_file=here/scene.yaml"}).sim.scene_file, "here/scene.yaml");
}

TEST(ConfigInclude, EmptySectionInTheIncludingFileChangesNothing) {
  const TempConfigDir dir("empty_section");
  dir.write("base.yaml", kBase);
  const std::string top = dir.write("top.yaml", "include: base.yaml\nloop:\n");
  EXPECT_EQ(load_config(top, {}).loop.mode, LoopMode::kRealTime);
}

TEST(ConfigInclude, ErrorNamesTheFileThatHoldsTheBadValue) {
  const TempConfigDir dir("provenance");
  const std::string base = dir.write("base.yaml", kBase + "capacity: {imu_queue: 0}\n");  // line 13
  const std::string top = dir.write("top.yaml", "include: base.yaml\nbackend: sim\n");
  EXPECT_EQ(file_load_error(top),
            base + ":13: capacity.imu_queue: out of range (got '0'; allowed [1, 65536])");
  // The same key set in the including file is reported there.
  const std::string fixed_top =
      dir.write("top2.yaml", "include: base.yaml\ncapacity: {imu_queue: 100000}\n");
  EXPECT_EQ(file_load_error(fixed_top),
            fixed_top + ":2: capacity.imu_queue: out of range (got '100000'; allowed [1, 65536])");
}

TEST(ConfigInclude, CycleIsRejectedNamingTheChain) {
  const TempConfigDir dir("cycle");
  const std::string a = dir.write("a.yaml", "include: b.yaml\n");
  const std::string b = dir.write("b.yaml", kMinimalConfig + "include: a.yaml\n");
  EXPECT_EQ(file_load_error(a), b + ":9: include: include cycle " + a + " -> " + b + " -> " + a +
                                    " (got 'a.yaml'; allowed a file not already being read)");
  const std::string self = dir.write("self.yaml", "include: ./self.yaml\n");
  EXPECT_TRUE(contains_all(file_load_error(self), {self + ":1: include: include cycle"}));
}

TEST(ConfigInclude, MissingIncludedFileIsNamed) {
  const TempConfigDir dir("missing_include");
  const std::string top = dir.write("top.yaml", "backend: sim\ninclude: nowhere.yaml\n");
  EXPECT_EQ(file_load_error(top), top + ":2: include: cannot read included file " + dir.path() +
                                      "/nowhere.yaml: no such file (got 'nowhere.yaml')");
}

TEST(ConfigInclude, IncludeMustBeAPath) {
  const TempConfigDir dir("include_type");
  const std::string top = dir.write("top.yaml", "include: [a.yaml, b.yaml]\n");
  EXPECT_TRUE(
      contains_all(file_load_error(top),
                   {top + ":1: include: expected the path of a YAML file", "[a.yaml, b.yaml]"}));
}

TEST(ConfigInclude, SyntaxErrorInAnIncludedFileNamesThatFile) {
  const TempConfigDir dir("include_syntax");
  const std::string base = dir.write("base.yaml", "loop:\n  mode: [lockstep\n");
  const std::string top = dir.write("top.yaml", "include: base.yaml\n");
  EXPECT_TRUE(contains_all(file_load_error(top), {base + ":", ": YAML syntax error: "}));
}

TEST(ConfigFiles, MissingConfigFileIsNamed) {
  EXPECT_EQ(file_load_error("/nonexistent/deckloc.yaml"),
            "/nonexistent/deckloc.yaml: cannot read config file: no such file");
  const TempConfigDir dir("directory");
  EXPECT_EQ(file_load_error(dir.path()),
            dir.path() + ": cannot read config file: not a regular file");
}

TEST(ConfigFiles, SyntaxErrorGivesFileAndLine) {
  EXPECT_EQ(
      config_test::load_error(kMinimalConfig + "loop:\n  mode: lockstep\n    lock_memory: true\n"),
      "test.yaml:11:16: YAML syntax error: illegal map value");
  const TempConfigDir dir("syntax");
  const std::string path = dir.write("bad.yaml", "backend: sim\nthreads: [\n  {name: a}\n");
  EXPECT_TRUE(contains_all(file_load_error(path), {path + ":", ": YAML syntax error: "}));
}

TEST(ConfigFiles, OneDocumentWithAMapAtTheTop) {
  EXPECT_EQ(config_test::load_error(kMinimalConfig + "---\nbackend: sim\n"),
            "test.yaml: holds 2 YAML documents (allowed one)");
  EXPECT_EQ(config_test::load_error("- backend\n- sim\n"),
            "test.yaml: the top level must be a map of keys (got '[backend, sim]'; allowed key: "
            "value lines)");
  EXPECT_TRUE(
      contains_all(config_test::load_error(""), {"test.yaml: backend: missing required key"}));
}

}  // namespace
}  // namespace deckloc::app
