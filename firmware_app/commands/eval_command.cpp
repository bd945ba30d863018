#include "firmware_app/commands/eval_command.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <locale>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "firmware_app/output/evaluation_json.hpp"
#include "firmware_app/output/evaluation_text_report.hpp"
#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "firmware_app/output/trajectory_evaluation.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"

namespace deckloc::app {
namespace {

constexpr std::string_view kCommandName = "deckloc eval";
constexpr int kJsonIndent = 2;

enum class OutputFormat { kText, kJson };

struct EvalCommandOptions {
  std::string gt_path;
  std::string est_path;
  std::string json_path;  // empty: no JSON file
  std::string uncertainty_path;  // empty: no reported uncertainty to judge
  OutputFormat format = OutputFormat::kText;
  EvaluationOptions evaluation;
  bool help = false;
};

// A command-line mistake: reported in one line followed by the usage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The defaults quoted come from the option structs, so the usage cannot drift from them.
std::string usage() {
  const EvaluationOptions defaults;
  std::ostringstream text;
  text.imbue(std::locale::classic());
  text << "usage: deckloc eval --gt FILE --est FILE [--uncertainty FILE] [--json FILE]\n"
          "                    [--format text|json] [--segment-length M]... [--max-time-diff S]\n"
          "  --gt FILE           ground-truth trajectory (TUM: t tx ty tz qx qy qz qw)\n"
          "  --est FILE          estimated trajectory (TUM)\n"
          "  --uncertainty FILE  the estimate's reported uncertainty (a run's "
          "fused_uncertainty.csv\n"
          "                      or predicted_uncertainty.csv): its NEES against the error\n"
          "  --json FILE         also write the results as JSON to FILE\n"
          "  --format text|json  what to print (default text)\n"
          "  --segment-length M  RPE segment length in metres, > 0; repeat for several\n"
          "                      (default";
  for (const double length : defaults.relative_pose_error.segment_lengths_m) text << ' ' << length;
  text << ")\n"
          "  --max-time-diff S   nearest-pose association tolerance in seconds, >= 0\n"
          "                      (default "
       << defaults.association.max_time_diff_s << ")\n";
  return text.str();
}

double parse_number(const std::string& flag, const std::string& text) {
  double value = 0.0;
  const char* const end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || !std::isfinite(value)) {
    throw UsageError(flag + " expects a number, got '" + text + "'");
  }
  return value;
}

EvalCommandOptions parse_arguments(const std::vector<std::string>& args) {
  EvalCommandOptions options;
  bool segment_lengths_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      return options;
    }
    const bool takes_value = flag == "--gt" || flag == "--est" || flag == "--json" ||
                             flag == "--uncertainty" || flag == "--format" ||
                             flag == "--segment-length" || flag == "--max-time-diff";
    if (!takes_value) throw UsageError("unknown argument '" + flag + "'");
    if (i + 1 >= args.size()) throw UsageError(flag + " needs a value");
    const std::string& value = args[++i];

    if (flag == "--gt") {
      options.gt_path = value;
    } else if (flag == "--est") {
      options.est_path = value;
    } else if (flag == "--uncertainty") {
      options.uncertainty_path = value;
    } else if (flag == "--json") {
      options.json_path = value;
    } else if (flag == "--format") {
      if (value == "text") {
        options.format = OutputFormat::kText;
      } else if (value == "json") {
        options.format = OutputFormat::kJson;
      } else {
        throw UsageError("--format must be text or json, got '" + value + "'");
      }
    } else if (flag == "--segment-length") {
      const double length = parse_number(flag, value);
      if (!(length > 0.0)) throw UsageError("--segment-length must be > 0, got '" + value + "'");
      // Given lengths replace the default rather than add to it.
      std::vector<double>& lengths = options.evaluation.relative_pose_error.segment_lengths_m;
      if (!segment_lengths_given) lengths.clear();
      segment_lengths_given = true;
      lengths.push_back(length);
    } else {  // --max-time-diff
      const double tolerance = parse_number(flag, value);
      if (tolerance < 0.0) throw UsageError("--max-time-diff must be >= 0, got '" + value + "'");
      options.evaluation.association.max_time_diff_s = tolerance;
    }
  }
  if (options.gt_path.empty()) throw UsageError("--gt FILE is required");
  if (options.est_path.empty()) throw UsageError("--est FILE is required");
  return options;
}

// Reads a trajectory; an empty one is an error too, since nothing could be evaluated.
est::Trajectory read_nonempty_trajectory(const std::string& path) {
  est::Trajectory trajectory = read_tum_trajectory(path);
  if (trajectory.empty()) throw std::runtime_error(path + ": no poses in trajectory file");
  return trajectory;
}

void write_json_file(const std::string& path, const nlohmann::json& json) {
  std::ofstream file(path, std::ios::out | std::ios::trunc);
  file << json.dump(kJsonIndent) << '\n';
  file.close();
  if (!file) throw std::runtime_error("cannot write JSON file '" + path + "'");
}

}  // namespace

int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  EvalCommandOptions options;
  try {
    options = parse_arguments(args);
  } catch (const UsageError& e) {
    err << kCommandName << ": " << e.what() << "\n" << usage();
    return kEvalExitUsage;
  }
  if (options.help) {
    out << usage();
    return kEvalExitOk;
  }

  try {
    const est::Trajectory gt = read_nonempty_trajectory(options.gt_path);
    const est::Trajectory estimate = read_nonempty_trajectory(options.est_path);
    std::optional<std::vector<est::ReportedPoseUncertainty>> uncertainty;
    if (!options.uncertainty_path.empty())
      uncertainty = read_pose_uncertainty_csv(options.uncertainty_path);
    const EvaluationSummary summary = evaluate_trajectories(gt, estimate, options.evaluation,
                                                            uncertainty ? &*uncertainty : nullptr);

    nlohmann::json json = to_json(summary);
    json["inputs"] = {{"ground_truth", options.gt_path}, {"estimate", options.est_path}};
    if (uncertainty) json["inputs"]["uncertainty"] = options.uncertainty_path;
    if (options.format == OutputFormat::kJson) {
      out << json.dump(kJsonIndent) << '\n';
    } else {
      out << "Ground truth: " << options.gt_path << "\nEstimate:     " << options.est_path << "\n";
      if (uncertainty) out << "Uncertainty:  " << options.uncertainty_path << "\n";
      write_evaluation_table(out, summary);
    }
    if (!options.json_path.empty()) write_json_file(options.json_path, json);

    if (summary.association.matched() == 0) {
      err << kCommandName << ": no estimate pose matched the ground truth in time; do both "
          << "files use the same clock?\n";
      return kEvalExitFailure;
    }
  } catch (const std::exception& e) {
    err << kCommandName << ": " << e.what() << "\n";
    return kEvalExitFailure;
  }
  return kEvalExitOk;
}

}  // namespace deckloc::app
