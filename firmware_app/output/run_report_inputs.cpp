#include "firmware_app/output/run_report_inputs.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

namespace deckloc::app::report {
namespace {

// Quaternions shorter than this are not rotations (a corrupt line), not something to normalise.
constexpr double kMinQuaternionNorm = 1e-6;

bool parse_double(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  while (begin < end && *begin == ' ') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

// A whole number >= 0, nothing else on the field.
bool parse_count(const std::string& text, long& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && value >= 0;
}

std::string problem(const std::string& path, std::size_t line, const std::string& what,
                    const std::string& text) {
  return path + ":" + std::to_string(line) + ": " + what + ": '" + text + "'";
}

// Opens `path` and checks its header line against `expected` (exact, for the fixed formats).
template <typename Row>
bool open_with_header(const std::string& path, std::ifstream& file, LoadedRows<Row>& loaded,
                      std::string& header) {
  file.open(path);
  if (!file) return false;
  loaded.present = true;
  if (!std::getline(file, header)) {
    loaded.problems.push_back(path + ":1: empty file, expected a header line");
    return false;
  }
  if (!header.empty() && header.back() == '\r') header.pop_back();
  return true;
}

template <typename Row, typename ParseRow>
LoadedRows<Row> read_fixed_csv(const std::string& path, const char* expected_header,
                               std::size_t columns, ParseRow parse_row) {
  LoadedRows<Row> loaded;
  std::ifstream file;
  std::string header;
  if (!open_with_header(path, file, loaded, header)) return loaded;
  if (header != expected_header) {
    loaded.problems.push_back(
        problem(path, 1, std::string("unexpected header, expected '") + expected_header + "'", header));
    return loaded;
  }
  std::string line;
  std::vector<std::string> fields;
  for (std::size_t number = 2; std::getline(file, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!split_csv_line(line, fields)) {
      loaded.problems.push_back(problem(path, number, "unterminated quote", line));
      continue;
    }
    if (fields.size() != columns) {
      loaded.problems.push_back(problem(
          path, number, "expected " + std::to_string(columns) + " fields, found " +
                            std::to_string(fields.size()), line));
      continue;
    }
    Row row;
    if (const std::string what = parse_row(fields, row); !what.empty()) {
      loaded.problems.push_back(problem(path, number, what, line));
      continue;
    }
    loaded.rows.push_back(std::move(row));
  }
  return loaded;
}

bool pose_from_fields(const std::vector<std::string>& fields, const std::array<int, 7>& column,
                      Eigen::Isometry3d& pose, std::string& what) {
  std::array<double, 7> v{};
  for (std::size_t i = 0; i < column.size(); ++i) {
    if (!parse_double(fields[column[i]], v[i])) {
      what = "not a finite number in column " + std::to_string(column[i] + 1);
      return false;
    }
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (q.norm() < kMinQuaternionNorm) {
    what = "quaternion of zero norm";
    return false;
  }
  pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

}  // namespace

bool split_csv_line(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return !quoted;
}

LoadedRows<HealthRow> read_health_csv(const std::string& path) {
  return read_fixed_csv<HealthRow>(
      path, "stamp_s,sensor,state,reason", 4,
      [](const std::vector<std::string>& f, HealthRow& row) -> std::string {
        if (!parse_double(f[0], row.stamp_s)) return "stamp_s is not a finite number";
        if (f[1].empty() || f[2].empty()) return "empty sensor or state";
        row.source = f[1];
        row.state = f[2];
        row.reason = f[3];
        return {};
      });
}

LoadedRows<TimingRow> read_timing_csv(const std::string& path) {
  return read_fixed_csv<TimingRow>(
      path, "task,data_stamp_s,wall_ms,cpu_ms,deadline_slip", 5,
      [](const std::vector<std::string>& f, TimingRow& row) -> std::string {
        if (f[0].empty()) return "empty task name";
        row.task = f[0];
        if (!parse_double(f[1], row.data_stamp_s)) return "data_stamp_s is not a finite number";
        if (!parse_double(f[2], row.wall_ms) || row.wall_ms < 0) return "wall_ms is not a number >= 0";
        if (!parse_double(f[3], row.cpu_ms) || row.cpu_ms < 0) return "cpu_ms is not a number >= 0";
        if (f[4] != "0" && f[4] != "1") return "deadline_slip is not 0 or 1";
        row.deadline_slip = f[4] == "1";
        return {};
      });
}

LoadedRows<ExtrinsicRow> read_extrinsic_csv(const std::string& path) {
  LoadedRows<ExtrinsicRow> loaded;
  std::ifstream file;
  std::string header;
  if (!open_with_header(path, file, loaded, header)) return loaded;
  std::vector<std::string> names;
  split_csv_line(header, names);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < names.size(); ++i) index[names[i]] = static_cast<int>(i);
  const auto column = [&](const std::string& name) {
    const auto it = index.find(name);
    return it == index.end() ? -1 : it->second;
  };
  const int stamp = column("stamp_s") >= 0 ? column("stamp_s") : column("t_s");
  const int status = column("status"), changes = column("changes_detected");
  const std::array<const char*, 7> pose_names{"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  std::array<int, 7> est{}, truth{};
  bool has_estimate = stamp >= 0, has_truth = true;
  for (std::size_t i = 0; i < pose_names.size(); ++i) {
    est[i] = column(pose_names[i]);
    truth[i] = column(std::string("true_") + pose_names[i]);
    has_estimate = has_estimate && est[i] >= 0;
    has_truth = has_truth && truth[i] >= 0;
  }
  if (!has_estimate) {
    loaded.problems.push_back(
        problem(path, 1, "header lacks stamp_s (or t_s) and tx,ty,tz,qx,qy,qz,qw", header));
    return loaded;
  }
  std::string line;
  std::vector<std::string> fields;
  for (std::size_t number = 2; std::getline(file, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!split_csv_line(line, fields) || fields.size() != names.size()) {
      loaded.problems.push_back(problem(path, number,
                                        "expected " + std::to_string(names.size()) + " fields", line));
      continue;
    }
    ExtrinsicRow row;
    std::string what;
    if (!parse_double(fields[stamp], row.stamp_s)) {
      loaded.problems.push_back(problem(path, number, "stamp is not a finite number", line));
      continue;
    }
    if (!pose_from_fields(fields, est, row.estimate, what)) {
      loaded.problems.push_back(problem(path, number, what, line));
      continue;
    }
    if (has_truth) {
      Eigen::Isometry3d t;
      if (!pose_from_fields(fields, truth, t, what)) {
        loaded.problems.push_back(problem(path, number, "truth: " + what, line));
        continue;
      }
      row.truth = t;
    }
    if (status >= 0) row.status = fields[status];
    if (changes >= 0) {
      long n = 0;
      if (!parse_count(fields[changes], n)) {
        loaded.problems.push_back(problem(path, number, "changes_detected is not a count", line));
        continue;
      }
      row.changes_detected = n;
    }
    loaded.rows.push_back(std::move(row));
  }
  return loaded;
}

FusionAccount read_fusion_account(const std::string& metrics_json_path) {
  FusionAccount account;
  std::ifstream file(metrics_json_path);
  if (!file) return account;
  try {
    const nlohmann::json metrics = nlohmann::json::parse(file);
    if (!metrics.contains("fusion")) return account;
    const nlohmann::json& fusion = metrics.at("fusion");
    account.nodes = fusion.at("nodes").get<std::uint64_t>();
    account.coasted_nodes = fusion.at("coasted_nodes").get<std::uint64_t>();
    for (const auto& [sensor, s] : fusion.at("sensors").items()) {
      for (const auto& [verdict, nodes] : s.at("verdict_nodes").items()) {
        account.verdicts.push_back({sensor, verdict, nodes.get<std::uint64_t>()});
      }
    }
    account.present = true;
  } catch (const nlohmann::json::exception& e) {
    account.verdicts.clear();
    account.problems.push_back(metrics_json_path + ": fusion section unreadable: " + e.what());
  }
  return account;
}

}  // namespace deckloc::app::report
