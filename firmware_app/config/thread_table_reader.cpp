#include "firmware_app/config/thread_table_reader.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <utility>

#include "firmware_app/config/yaml_field_reader.hpp"

namespace deckloc::app {

namespace {

// The ranges config_types.hpp documents for ThreadConfig.
constexpr int kNoPinning = -1;
constexpr int kHighestCpu = 255;
constexpr int kHighestFifoPriority = 99;  // SCHED_FIFO priorities are 1..99; 0 = normal
constexpr double kLongestPeriodMs = 10000;
constexpr NumberRange kCpuRange = NumberRange::closed(kNoPinning, kHighestCpu);
constexpr NumberRange kPriorityRange = NumberRange::closed(0, kHighestFifoPriority);
constexpr NumberRange kPeriodicPeriodRange = NumberRange::above(0, kLongestPeriodMs);
constexpr NumberRange kAnyPeriodRange = NumberRange::closed(0, kLongestPeriodMs);
constexpr NumberRange kDeadlineRange = NumberRange::closed(0, kLongestPeriodMs);

constexpr const char* kPeriodKey = "period_ms";

bool is_task_name(const std::string& name) {
  const std::vector<std::string>& tasks = task_names();
  return std::find(tasks.begin(), tasks.end(), name) != tasks.end();
}

void check_period(FieldReader& entry, const ThreadConfig& thread) {
  const std::string period_path = entry.path_of(kPeriodKey);
  if (thread.trigger == TaskTrigger::kPeriodic) {
    if (!entry.has(kPeriodKey)) {
      entry.fail(period_path, "missing required key for a periodic task", std::nullopt,
                 kPeriodicPeriodRange.describe());
    }
    if (!kPeriodicPeriodRange.contains(thread.period_ms)) {
      entry.fail(period_path, "a periodic task needs a period above 0",
                 format_number(thread.period_ms), kPeriodicPeriodRange.describe());
    }
  } else if (thread.period_ms != 0) {
    entry.fail(period_path,
               "must be 0 for a " + choice_name(trigger_choices(), thread.trigger) +
                   "-triggered task (only periodic tasks have a period)",
               format_number(thread.period_ms), "0");
  }
}

ThreadConfig read_thread(const ConfigTree& tree, const YAML::Node& node, const std::string& path) {
  FieldReader entry(tree, node, path);
  ThreadConfig thread;
  entry.read_text("name", thread.name, Need::kRequired);
  entry.read_whole_number("cpu", thread.cpu, kCpuRange);
  entry.read_whole_number("priority", thread.priority, kPriorityRange);
  entry.read_choice("trigger", thread.trigger, trigger_choices(), Need::kRequired);
  entry.read_number(kPeriodKey, thread.period_ms, kAnyPeriodRange);
  entry.read_number("deadline_ms", thread.deadline_ms, kDeadlineRange);
  entry.finish();
  if (!is_task_name(thread.name)) {
    entry.fail(entry.path_of("name"), "unknown task", thread.name, describe_task_names());
  }
  check_period(entry, thread);
  return thread;
}

[[noreturn]] void fail_at(const ConfigTree& tree, const std::string& key_path,
                          const std::string& problem, std::optional<std::string> got,
                          const std::string& allowed) {
  throw_problem({tree.origin_of(key_path), key_path, problem, std::move(got), allowed});
}

std::string names_given(const std::vector<ThreadConfig>& threads) {
  std::string names;
  for (const ThreadConfig& thread : threads) names += (names.empty() ? "" : ", ") + thread.name;
  return names;
}

void check_every_task_present(const ConfigTree& tree, const std::vector<ThreadConfig>& threads,
                              const std::string& key_path) {
  for (const std::string& task : task_names()) {
    const bool present = std::any_of(threads.begin(), threads.end(),
                                     [&task](const ThreadConfig& t) { return t.name == task; });
    if (!present) {
      fail_at(tree, key_path, "no entry for task '" + task + "'", names_given(threads),
              "each of " + describe_task_names() + " exactly once");
    }
  }
}

}  // namespace

std::string describe_task_names() {
  std::string names;
  for (const std::string& task : task_names()) names += (names.empty() ? "" : "|") + task;
  return names;
}

std::vector<ThreadConfig> read_thread_table(const ConfigTree& tree, const YAML::Node& table,
                                            const std::string& key_path) {
  if (!table.IsSequence()) {
    fail_at(tree, key_path, "expected a sequence of thread entries", describe_value(table),
            "one {name, cpu, priority, trigger, period_ms, deadline_ms} per task");
  }
  std::vector<ThreadConfig> threads;
  std::map<std::string, std::string> entry_of_task;  // task name -> key path of its entry
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string entry_path = element_key_path(key_path, i);
    ThreadConfig thread = read_thread(tree, table[i], entry_path);
    const auto [earlier, is_first] = entry_of_task.emplace(thread.name, entry_path);
    if (!is_first) {
      fail_at(tree, child_key_path(entry_path, "name"),
              "duplicate task, already in " + earlier->second, thread.name, "each task once");
    }
    threads.push_back(std::move(thread));
  }
  check_every_task_present(tree, threads, key_path);
  return threads;
}

}  // namespace deckloc::app
