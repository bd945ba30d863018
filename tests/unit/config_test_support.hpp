#pragma once
// Shared by the Config* tests: a minimal valid config, error-message checks, temporary config
// files, and field-by-field equality of ServiceConfig.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <tuple>
#include <vector>

#include "firmware_app/config/config_loader.hpp"

namespace deckloc::app::config_test {

// The smallest config that loads: a backend and the thread table (lines 1..8). Tests append
// sections after it, so a key they add on the next line is on line 9.
inline const std::string kMinimalConfig =
    "backend: sim\n"
    "threads:\n"
    "  - {name: acquisition, cpu: 0, priority: 60, trigger: sensor}\n"
    "  - {name: visual_odometry, cpu: 1, priority: 50, trigger: queue, deadline_ms: 33}\n"
    "  - {name: lidar_odometry, cpu: 0, priority: 55, trigger: queue}\n"
    "  - {name: fusion, cpu: 0, priority: 58, trigger: queue}\n"
    "  - {name: calibration, cpu: 1, priority: 10, trigger: periodic, period_ms: 1000}\n"
    "  - {name: output, cpu: 1, priority: 40, trigger: periodic, period_ms: 20}\n";

inline const std::string kTestSource = "test.yaml";

inline std::string repo_file(const std::string& relative) {
  return std::string(DECKLOC_SOURCE_DIR) + "/" + relative;
}

// Passes when `text` contains every one of `parts`; shows the text otherwise.
inline ::testing::AssertionResult contains_all(const std::string& text,
                                               std::initializer_list<std::string> parts) {
  for (const std::string& part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << part << "' not in: " << text;
    }
  }
  return ::testing::AssertionSuccess();
}

// The message of the ConfigError that `load` throws. Fails the test when it throws none, or a
// message spanning several lines.
template <typename Load>
std::string error_of(Load load) {
  try {
    load();
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    return message;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return "";
}

inline std::string load_error(const std::string& yaml,
                              const std::vector<std::string>& overrides = {}) {
  return error_of([&] { load_config_from_string(yaml, kTestSource, overrides); });
}

inline std::string file_load_error(const std::string& path,
                                   const std::vector<std::string>& overrides = {}) {
  return error_of([&] { load_config(path, overrides); });
}

// A fresh directory for config files, removed with the object.
class TempConfigDir {
 public:
  explicit TempConfigDir(const std::string& test_name)
      : dir_(std::filesystem::temp_directory_path() /
             ("deckloc_config_test_" + test_name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempConfigDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  TempConfigDir(const TempConfigDir&) = delete;
  TempConfigDir& operator=(const TempConfigDir&) = delete;

  // Writes `text` to `name` (which may contain subdirectories) and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path path = dir_ / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path() const { return dir_.string(); }

 private:
  std::filesystem::path dir_;
};

inline auto fields_of(const TransformConfig& t) { return std::tie(t.xyz_m, t.rpy_deg); }
inline auto fields_of(const CameraConfig& c) {
  return std::tuple_cat(std::tie(c.enabled, c.rate_hz, c.max_width, c.max_height, c.fx, c.fy, c.cx,
                                 c.cy, c.baseline_m),
                        fields_of(c.T_body_camera));
}
inline auto fields_of(const LidarConfig& l) {
  return std::tuple_cat(
      std::tie(l.enabled, l.rate_hz, l.beams, l.max_points, l.min_range_m, l.max_range_m),
      fields_of(l.T_body_lidar));
}
inline auto fields_of(const CalibrationConfig& c) {
  return std::tie(c.max_frames, c.max_translation_offset_m, c.max_rotation_offset_deg, c.min_projected_points,
                  c.max_range_m, c.capture_blur_px, c.online, c.window_pairs, c.pair_span_s,
                  c.max_interpolation_gap_s, c.min_new_pairs, c.rotation_sigma_deg, c.translation_sigma_m,
                  c.change_gate_chi2, c.change_confirmations, c.apply_to_fusion, c.write_overlay, c.overlay_at_s);
}
inline auto fields_of(const ThreadConfig& t) {
  return std::tie(t.name, t.cpu, t.priority, t.trigger, t.period_ms, t.deadline_ms);
}

// Every field except source_file, which names where a config was read from, not what it says.
inline bool same_events(const SimConfig& a, const SimConfig& b) {
  if (a.faults.size() != b.faults.size() || a.mount_shifts.size() != b.mount_shifts.size()) return false;
  for (std::size_t i = 0; i < a.faults.size(); ++i) {
    const auto &fa = a.faults[i], &fb = b.faults[i];
    if (std::tie(fa.kind, fa.start_s, fa.duration_s, fa.lighting) !=
        std::tie(fb.kind, fb.start_s, fb.duration_s, fb.lighting)) return false;
  }
  for (std::size_t i = 0; i < a.mount_shifts.size(); ++i) {
    const auto &ma = a.mount_shifts[i], &mb = b.mount_shifts[i];
    if (std::tie(ma.sensor, ma.start_s, ma.ramp_s, ma.step.xyz_m, ma.step.rpy_deg) !=
        std::tie(mb.sensor, mb.start_s, mb.ramp_s, mb.step.xyz_m, mb.step.rpy_deg)) return false;
  }
  return true;
}

inline bool same_values(const ServiceConfig& a, const ServiceConfig& b) {
  if (a.threads.size() != b.threads.size()) return false;
  for (std::size_t i = 0; i < a.threads.size(); ++i) {
    if (fields_of(a.threads[i]) != fields_of(b.threads[i])) return false;
  }
  const auto& ca = a.capacity;
  const auto& cb = b.capacity;
  return a.backend == b.backend && a.loop.mode == b.loop.mode &&
         a.loop.max_duration_s == b.loop.max_duration_s &&
         a.loop.lock_memory == b.loop.lock_memory &&
         fields_of(a.sensors.camera) == fields_of(b.sensors.camera) &&
         fields_of(a.sensors.lidar) == fields_of(b.sensors.lidar) &&
         a.sensors.imu.enabled == b.sensors.imu.enabled &&
         a.sensors.imu.rate_hz == b.sensors.imu.rate_hz &&
         a.replay.sequence_dir == b.replay.sequence_dir &&
         a.replay.ground_truth_file == b.replay.ground_truth_file &&
         a.replay.playback_speed == b.replay.playback_speed &&
         a.sim.scenario_name == b.sim.scenario_name && a.sim.seed == b.sim.seed &&
         a.sim.duration_s == b.sim.duration_s && a.sim.scene_file == b.sim.scene_file &&
         a.sim.sea_state == b.sim.sea_state && a.sim.shake_scale == b.sim.shake_scale &&
         a.sim.lighting == b.sim.lighting && a.sim.camera_scale == b.sim.camera_scale &&
         a.sim.route == b.sim.route && same_events(a.sim, b.sim) &&
         std::tie(ca.stereo_frame_pool, ca.lidar_scan_pool, ca.camera_queue, ca.lidar_queue,
                  ca.imu_queue, ca.odometry_queue, ca.output_queue, ca.calibration_queue) ==
             std::tie(cb.stereo_frame_pool, cb.lidar_scan_pool, cb.camera_queue, cb.lidar_queue,
                      cb.imu_queue, cb.odometry_queue, cb.output_queue, cb.calibration_queue) &&
         fields_of(a.calibration) == fields_of(b.calibration) &&
         a.output.pose_rate_hz == b.output.pose_rate_hz &&
         a.output.write_groundtruth == b.output.write_groundtruth &&
         a.output.write_report == b.output.write_report;
}

}  // namespace deckloc::app::config_test
