#pragma once
// Readers of a run directory's CSV outputs for report.html. A missing file is "absent"; a bad line
// is recorded as a problem "FILE:LINE: what: 'text'" and skipped, so one broken line costs one
// sample, never the report (the section that uses the file prints the problems).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace deckloc::app::report {

template <typename Row>
struct LoadedRows {
  bool present = false;               // the file exists and could be opened
  std::vector<Row> rows;              // the lines that parsed, in file order
  std::vector<std::string> problems;  // every line or file that did not
};

// health.csv: stamp_s,sensor,state,reason (reason quoted, "" for a quote).
struct HealthRow {
  double stamp_s = 0.0;
  std::string source;  // sensor or estimator name
  std::string state;   // ok, weak, degenerate, lost, error, ended
  std::string reason;
};

// timing.csv: task,data_stamp_s,wall_ms,cpu_ms,deadline_slip.
struct TimingRow {
  std::string task;
  double data_stamp_s = 0.0;
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
  bool deadline_slip = false;
};

// extrinsic.csv: the calibration's estimate of T_camera_lidar over time. Columns are found by
// header name: stamp_s (or t_s), tx,ty,tz,qx,qy,qz,qw (the estimate) and, when the input knows
// it (the simulator), true_tx,true_ty,true_tz,true_qx,true_qy,true_qz,true_qw; status and
// changes_detected are read when present. Other columns are ignored, so the calibration task may
// add its own (cost, ...).
struct ExtrinsicRow {
  double stamp_s = 0.0;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> truth;
  std::string status;                    // empty when the file has no status column
  std::optional<long> changes_detected;  // mount changes the calibration has taken so far
};

// metrics.json's fusion section (firmware_app/commands/metrics_json.cpp): the nodes, and per
// sensor the nodes of each verdict it was given.
struct FusionVerdictRow {
  std::string sensor, verdict;
  std::uint64_t nodes = 0;
};
struct FusionAccount {
  bool present = false;  // metrics.json holds a fusion section
  std::uint64_t nodes = 0, coasted_nodes = 0;
  std::vector<FusionVerdictRow> verdicts;  // by sensor, then verdict, as in the file
  std::vector<std::string> problems;      // an unreadable file or section
};

// Splits one CSV line into fields; double-quoted fields may hold commas and "" for a quote.
// Returns false for an unterminated quote.
bool split_csv_line(const std::string& line, std::vector<std::string>& fields);

LoadedRows<HealthRow> read_health_csv(const std::string& path);
LoadedRows<TimingRow> read_timing_csv(const std::string& path);
LoadedRows<ExtrinsicRow> read_extrinsic_csv(const std::string& path);
// Absent file or section: not present, no problem (a run without fusion has none).
FusionAccount read_fusion_account(const std::string& metrics_json_path);

}  // namespace deckloc::app::report
