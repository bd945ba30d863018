#include "firmware_app/commands/run_command.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "firmware_app/commands/metrics_json.hpp"
#include "firmware_app/commands/run_arguments.hpp"
#include "firmware_app/commands/stop_signals.hpp"
#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/output/evaluation_json.hpp"
#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "firmware_app/output/run_report.hpp"
#include "firmware_app/output/trajectory_evaluation.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "firmware_app/service/service.hpp"

namespace deckloc::app {
namespace {

constexpr const char* kRunUsage =
    "usage: deckloc run [--config FILE] [--set key.path=value]... --out DIR";

// The estimate files a run may write, best first; each is judged against groundtruth.tum.
constexpr const char* kEstimateFiles[] = {"fused.tum", "predicted.tum", "vo.tum", "lo.tum"};

struct EstimateAccuracy {
  std::string file;
  EvaluationSummary summary;
};

// Accuracy of every estimate the run wrote against its ground truth (none without ground truth).
std::vector<EstimateAccuracy> evaluate_estimates(const std::string& out_dir) {
  std::vector<EstimateAccuracy> result;
  const std::filesystem::path dir(out_dir);
  if (!std::filesystem::exists(dir / "groundtruth.tum")) return result;
  const est::Trajectory gt = read_tum_trajectory((dir / "groundtruth.tum").string());
  if (gt.empty()) return result;
  for (const char* file : kEstimateFiles) {
    if (!std::filesystem::exists(dir / file)) continue;
    const est::Trajectory estimate = read_tum_trajectory((dir / file).string());
    if (estimate.empty()) continue;
    const std::string uncertainty_file = uncertainty_file_for(file);
    if (!uncertainty_file.empty() && std::filesystem::exists(dir / uncertainty_file)) {
      const std::vector<est::ReportedPoseUncertainty> u =
          read_pose_uncertainty_csv((dir / uncertainty_file).string());
      result.push_back({file, evaluate_trajectories(gt, estimate, {}, &u)});
    } else {
      result.push_back({file, evaluate_trajectories(gt, estimate)});
    }
  }
  return result;
}

void print_accuracy(std::ostream& out, const std::vector<EstimateAccuracy>& accuracy) {
  if (accuracy.empty()) {
    out << "\n  accuracy: no estimate against ground truth (no groundtruth.tum, or no estimator wrote"
           " a trajectory)\n";
    return;
  }
  out << "\n  accuracy against ground truth (ATE after SE(3) alignment; deckloc eval for more):\n";
  for (const EstimateAccuracy& a : accuracy) {
    const auto& aligned = a.summary.ate.aligned;
    out << "    " << std::left << std::setw(15) << a.file << std::right << std::setprecision(3)
        << "ATE RMSE " << aligned.position_m.rmse << " m, max " << aligned.position_m.max
        << " m over " << a.summary.association.matched() << " poses";
    if (a.summary.drift_percent_per_10m) {
      out << "; drift " << std::setprecision(2) << *a.summary.drift_percent_per_10m << " % per 10 m";
    }
    out << "\n";
    const auto& c = a.summary.covariance_consistency;
    if (c && c->samples > 0) {
      out << "    " << std::setw(15) << ""
          << "its uncertainty: horizontal NEES " << std::setprecision(3) << c->mean_horizontal_nees
          << " (2 if honest), " << std::setprecision(1) << 100.0 * c->fraction_within_95
          << " % inside the 95 % ellipse, heading NEES " << std::setprecision(3) << c->mean_yaw_nees
          << " (1 if honest)\n";
    }
  }
}

void print_summary(std::ostream& out, const ServiceConfig& cfg, const std::string& backend,
                   const RunReport& r, const std::string& out_dir,
                   const std::vector<EstimateAccuracy>& accuracy) {
  const auto& s = r.acquisition.sensors;
  std::uint64_t errors = 0, dropped = 0;
  for (const auto& c : s) errors += c.read_errors;
  for (const auto& q : r.queues) dropped += q.dropped;
  out << "deckloc run: " << backend << " ("
      << (cfg.loop.mode == LoopMode::kLockStep ? "lock-step" : "real-time") << "), "
      << std::fixed << std::setprecision(1)
      << to_seconds(r.acquisition.last_stamp - r.acquisition.first_stamp) << " s of data in "
      << r.wall_time_s << " s\n";
  out << "  input: " << s[0].samples << " stereo frames, " << s[1].samples << " lidar scans, "
      << s[2].samples << " imu samples, " << s[3].samples << " ground-truth poses; " << errors
      << " read errors; " << dropped << " queue drops\n";
  out << "  tasks (wall ms mean / p99 / slips):";
  for (const auto& t : r.tasks) {
    if (t.activations == 0) continue;
    out << "\n    " << std::left << std::setw(16) << t.name << std::right << std::setprecision(3)
        << t.wall_mean_ms << " / " << t.wall_p99_ms << " / " << t.deadline_slips;
  }
  print_accuracy(out, accuracy);
  if (r.fusion.ran) {
    const FusionRunSummary& f = r.fusion;
    out << "  fusion: " << f.counters.nodes << " nodes (" << f.counters.coasted_nodes << " coasted); left out at "
        << f.excluded_nodes[0] << " (camera) and " << f.excluded_nodes[1] << " (lidar); "
        << f.counters.camera_mount_steps << " camera-mount steps (" << f.counters.camera_mount_steps_undone
        << " undone)\n";
  }
  if (r.can) {
    const can::PublisherStats& c = r.can->publisher;
    out << "  can: " << c.poses_published << " poses published (" << c.poses_withheld
        << " withheld by the mode, " << c.poses_rate_limited << " over the rate); frames "
        << c.frames_sent << " sent, " << c.frames_queued << " queued, " << c.frames_refused
        << " refused, " << r.can->tx_dropped << " dropped; " << c.saturated_signals
        << " saturated signals\n";
  }
  for (const auto& w : r.warnings) out << "  warning: " << w << "\n";
  for (const auto& e : r.task_errors) out << "  error: " << e << "\n";
  if (!r.drained) out << "  error: the pipeline did not drain; some inputs were not processed\n";
  out << "  outputs: " << out_dir << "/ (metrics.json, health.csv, timing.csv"
      << (cfg.output.write_groundtruth && s[3].samples > 0 ? ", groundtruth.tum" : "");
  for (const char* file : kEstimateFiles) {
    if (std::filesystem::exists(std::filesystem::path(out_dir) / file)) out << ", " << file;
  }
  for (const char* file :
       {"fused_uncertainty.csv", "predicted_uncertainty.csv", "extrinsic.csv", "overlay.png"}) {
    if (std::filesystem::exists(std::filesystem::path(out_dir) / file)) out << ", " << file;
  }
  out << ", config.yaml)\n";
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

std::string default_config_path() { return std::string(DECKLOC_SOURCE_DIR) + "/config/demo.yaml"; }

int run_run_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  RunArguments a;
  if (!parse_command_arguments("run", kRunUsage, ConfigFlag::kOptional, args, a, err)) {
    return kCommandExitUsageError;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) {
    err << "deckloc run: cannot create output directory " << a.out_dir << ": " << ec.message() << "\n";
    return kCommandExitFailure;
  }
  if (a.config_path.empty()) {
    // The embedded default: the simulator's nominal deck scenario, shortened (config/demo.yaml).
    out << "deckloc run: no --config, using the embedded default " << default_config_path() << "\n";
    a.config_path = default_config_path();
  }
  int exit_code = 0;
  const std::optional<ServiceConfig> loaded = load_command_config("run", a, err, exit_code);
  if (!loaded) return exit_code;
  const ServiceConfig& cfg = *loaded;

  try {
    write_text_file(a.out_dir + "/config.yaml", to_yaml(cfg));
    std::unique_ptr<hal::Backend> backend = open_backend(cfg);
    const std::atomic<bool>& stop = install_stop_signal_handlers();
    const RunReport report = run_service(cfg, *backend, a.out_dir, stop);
    const std::vector<EstimateAccuracy> accuracy = evaluate_estimates(a.out_dir);
    nlohmann::json metrics = run_report_to_json(cfg, backend->name(), report);
    for (const EstimateAccuracy& e : accuracy) metrics["accuracy"][e.file] = to_json(e.summary);
    write_text_file(a.out_dir + "/metrics.json", metrics.dump(2) + "\n");
    print_summary(out, cfg, backend->name(), report, a.out_dir, accuracy);
    // The report reads back the files above; its input problems are shown in it, not fatal.
    const RunReportResult html = write_run_report(a.out_dir);
    if (!html.path.empty()) out << "  report: " << html.path << "\n";
    for (const std::string& p : html.problems) out << "  report warning: " << p << "\n";
    return report.task_errors.empty() && report.drained ? 0 : 1;
  } catch (const std::exception& e) {
    err << "deckloc run: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace deckloc::app
