// The static thread table: every task exactly once, triggers by name, periods only for periodic
// tasks; messages name the entry as threads[N].
#include <gtest/gtest.h>

#include "tests/unit/config_test_support.hpp"

namespace deckloc::app {
namespace {

using config_test::contains_all;
using config_test::load_error;

// Table rows in the order of task_names(); line N of the config is row N - 2 (threads[N - 3]).
const std::vector<std::string> kRows = {
    "{name: acquisition, cpu: 0, priority: 60, trigger: sensor}",
    "{name: visual_odometry, cpu: 1, priority: 50, trigger: queue, deadline_ms: 33}",
    "{name: lidar_odometry, cpu: 0, priority: 55, trigger: queue, deadline_ms: 100}",
    "{name: fusion, cpu: 0, priority: 58, trigger: queue, deadline_ms: 10}",
    "{name: calibration, cpu: 1, priority: 10, trigger: periodic, period_ms: 1000}",
    "{name: output, cpu: 1, priority: 40, trigger: periodic, period_ms: 20}"};

std::string config_with_rows(const std::vector<std::string>& rows) {
  std::string yaml = "backend: sim\nthreads:\n";
  for (const std::string& row : rows) yaml += "  - " + row + "\n";
  return yaml;
}

std::vector<std::string> rows_with(std::size_t index, const std::string& row) {
  std::vector<std::string> rows = kRows;
  rows[index] = row;
  return rows;
}

TEST(ConfigThreads, TableKeepsItsOrderAndValues) {
  std::vector<std::string> rows = kRows;
  std::swap(rows[0], rows[5]);
  const ServiceConfig cfg = load_config_from_string(config_with_rows(rows), "t.yaml", {});
  ASSERT_EQ(cfg.threads.size(), 6u);
  EXPECT_EQ(cfg.threads[0].name, "output");
  EXPECT_EQ(cfg.threads[0].trigger, TaskTrigger::kPeriodic);
  EXPECT_EQ(cfg.threads[0].period_ms, 20);
  EXPECT_EQ(cfg.threads[5].name, "acquisition");
  EXPECT_EQ(cfg.threads[5].trigger, TaskTrigger::kSensor);
  EXPECT_EQ(cfg.threads[5].priority, 60);
  EXPECT_EQ(cfg.threads[2].deadline_ms, 100);
  EXPECT_EQ(cfg.threads[2].cpu, 0);
}

TEST(ConfigThreads, UnpinnedNormalSchedulingIsTheDefault) {
  const ServiceConfig cfg = load_config_from_string(
      config_with_rows(rows_with(3, "{name: fusion, trigger: queue}")), "t.yaml", {});
  EXPECT_EQ(cfg.threads[3].cpu, -1);
  EXPECT_EQ(cfg.threads[3].priority, 0);
}

TEST(ConfigThreads, DuplicateTaskIsRejected) {
  EXPECT_EQ(load_error(config_with_rows(rows_with(4, "{name: fusion, trigger: queue}"))),
            "test.yaml:7: threads[4].name: duplicate task, already in threads[3] (got 'fusion'; "
            "allowed each task once)");
}

TEST(ConfigThreads, MissingTaskIsRejected) {
  std::vector<std::string> rows = kRows;
  rows.pop_back();
  EXPECT_EQ(load_error(config_with_rows(rows)),
            "test.yaml:2: threads: no entry for task 'output' (got 'acquisition, visual_odometry, "
            "lidar_odometry, fusion, calibration'; allowed each of acquisition|visual_odometry|"
            "lidar_odometry|fusion|calibration|output exactly once)");
}

TEST(ConfigThreads, UnknownTaskListsTheTasks) {
  EXPECT_TRUE(contains_all(load_error(config_with_rows(rows_with(1, "{name: vo, trigger: queue}"))),
                           {"test.yaml:4: threads[1].name: unknown task (got 'vo'; allowed "
                            "acquisition|visual_odometry|"}));
}

TEST(ConfigThreads, PeriodicTaskNeedsAPeriod) {
  EXPECT_EQ(load_error(config_with_rows(rows_with(4, "{name: calibration, trigger: periodic}"))),
            "test.yaml:7: threads[4].period_ms: missing required key for a periodic task "
            "(allowed (0, 10000])");
  EXPECT_EQ(load_error(config_with_rows(
                rows_with(4, "{name: calibration, trigger: periodic, period_ms: 0}"))),
            "test.yaml:7: threads[4].period_ms: a periodic task needs a period above 0 (got '0'; "
            "allowed (0, 10000])");
}

TEST(ConfigThreads, OtherTasksMustHaveNoPeriod) {
  EXPECT_EQ(
      load_error(config_with_rows(rows_with(3, "{name: fusion, trigger: queue, period_ms: 5}"))),
      "test.yaml:6: threads[3].period_ms: must be 0 for a queue-triggered task (only "
      "periodic tasks have a period) (got '5'; allowed 0)");
  EXPECT_TRUE(contains_all(load_error(config_with_rows(
                               rows_with(0, "{name: acquisition, trigger: sensor, period_ms: 1}"))),
                           {"threads[0].period_ms: must be 0 for a sensor-triggered task"}));
}

TEST(ConfigThreads, OutOfRangeFieldNamesTheEntry) {
  EXPECT_EQ(load_error(config_with_rows(
                rows_with(2, "{name: lidar_odometry, priority: 120, trigger: queue}"))),
            "test.yaml:5: threads[2].priority: out of range (got '120'; allowed [0, 99])");
  EXPECT_TRUE(contains_all(
      load_error(config_with_rows(rows_with(2, "{name: lidar_odometry, cpu: -2, trigger: queue}"))),
      {"threads[2].cpu: out of range", "[-1, 255]"}));
  EXPECT_TRUE(contains_all(load_error(config_with_rows(rows_with(
                               2, "{name: lidar_odometry, trigger: queue, deadline_ms: -1}"))),
                           {"threads[2].deadline_ms: out of range", "[0, 10000]"}));
}

TEST(ConfigThreads, TriggerIsOneOfTheNames) {
  EXPECT_EQ(load_error(config_with_rows(rows_with(3, "{name: fusion, trigger: timer}"))),
            "test.yaml:6: threads[3].trigger: unknown choice (got 'timer'; allowed "
            "sensor|queue|periodic)");
  EXPECT_EQ(
      load_error(config_with_rows(rows_with(3, "{name: fusion}"))),
      "test.yaml:6: threads[3].trigger: missing required key (allowed sensor|queue|periodic)");
}

TEST(ConfigThreads, EntryKeysAreChecked) {
  EXPECT_TRUE(contains_all(
      load_error(config_with_rows(rows_with(3, "{name: fusion, trigger: queue, prio: 5}"))),
      {"test.yaml:6: threads[3].prio: unknown key",
       "name, cpu, priority, trigger, period_ms, deadline_ms"}));
  EXPECT_TRUE(contains_all(load_error(config_with_rows(rows_with(3, "{trigger: queue}"))),
                           {"test.yaml:6: threads[3].name: missing required key"}));
  EXPECT_TRUE(contains_all(load_error(config_with_rows(rows_with(3, "fusion"))),
                           {"test.yaml:6: threads[3]: expected a map of keys (got 'fusion'"}));
}

TEST(ConfigThreads, TableMustBeASequence) {
  EXPECT_TRUE(contains_all(
      load_error("backend: sim\nthreads: {fusion: 1}\n"),
      {"test.yaml:2: threads: expected a sequence of thread entries", "got '{fusion: 1}'"}));
}

}  // namespace
}  // namespace deckloc::app
