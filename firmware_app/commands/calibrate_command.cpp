#include "firmware_app/commands/calibrate_command.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>

#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/mutual_information_covariance.hpp"
#include "firmware_app/commands/calibrate_command_inputs.hpp"
#include "firmware_app/commands/calibrate_command_outputs.hpp"
#include "firmware_app/commands/run_arguments.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

constexpr const char* kUsage =
    "usage: deckloc calibrate --config FILE --set replay.sequence_dir=DIR [--set key.path=value]... --out OUT";
constexpr double kDegToRad = M_PI / 180.0;
// The capture level's pattern-search steps: it starts at about the start error it is meant to
// absorb (10 cm, 3 degrees ~ 0.05 rad) and hands over to the library's coarse level at about that
// level's initial steps' eighth.
constexpr double kCaptureTranslationStepM = 0.08;
constexpr double kCaptureRotationStepRad = 0.03;
constexpr double kCaptureFinalTranslationStepM = 0.01;
constexpr double kCaptureFinalRotationStepRad = 0.002;

est::calib::MutualInformationConfig mi_config_of(const CalibrationConfig& c) {
  est::calib::MutualInformationConfig mi;
  mi.min_projected_points = c.min_projected_points;
  mi.max_translation_offset_m = c.max_translation_offset_m;
  mi.max_rotation_offset_rad = c.max_rotation_offset_deg * kDegToRad;
  mi.max_range_m = c.max_range_m;
  if (c.capture_blur_px > 0.0) {
    // The coarsest level: the library's coarse level with a wider blur and steps (measured on the
    // simulated deck at 960x540, with max_range_m 40: from one start 10 cm / 3 degrees off, the
    // library's two levels stopped 1.5 degrees off, with this level first within 0.1 degrees; from
    // two other starts both end 1-3 degrees off - see tests/scenario/calibrate_check.cpp).
    est::calib::SearchLevel capture = mi.levels.front();
    capture.image_blur_sigma_px = c.capture_blur_px;
    capture.initial_translation_step_m = kCaptureTranslationStepM;
    capture.initial_rotation_step_rad = kCaptureRotationStepRad;
    capture.final_translation_step_m = kCaptureFinalTranslationStepM;
    capture.final_rotation_step_rad = kCaptureFinalRotationStepRad;
    mi.levels.insert(mi.levels.begin(), capture);
  }
  return mi;
}

void print_difference(std::ostream& out, const char* what, const est::Isometry3& T, const est::Isometry3& T_ref) {
  const est::calib::Vector6 d = est::calib::extrinsic_difference(T, T_ref);
  out << what << std::fixed << std::setprecision(4) << ": t [" << d[0] << ", " << d[1] << ", " << d[2] << "] m, r ["
      << std::setprecision(3) << d[3] / kDegToRad << ", " << d[4] / kDegToRad << ", " << d[5] / kDegToRad
      << "] deg (camera frame)\n";
}

}  // namespace

int run_calibrate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const CommandStart start = start_config_command("calibrate", kUsage, args, err);
  if (!start.ok()) return start.exit_code;
  const RunArguments& a = start.arguments;
  const ServiceConfig& cfg = start.config;
  if (cfg.replay.sequence_dir.empty()) {
    err << "deckloc calibrate: replay.sequence_dir is required (--set replay.sequence_dir=DIR)\n" << kUsage << "\n";
    return kCommandExitUsageError;
  }

  CalibrationReport report;
  report.sequence_dir = cfg.replay.sequence_dir;
  CalibrationInputs inputs;
  const est::calib::MutualInformationConfig mi = mi_config_of(cfg.calibration);
  try {
    std::filesystem::create_directories(a.out_dir);
    const est::Isometry3 fallback = sim::isometry_from_pose(to_pose(cfg.sensors.camera.T_body_camera)).inverse() *
                                    sim::isometry_from_pose(to_pose(cfg.sensors.lidar.T_body_lidar));
    inputs = read_calibration_inputs(cfg.replay.sequence_dir, cfg.calibration.max_frames, fallback);
    report.inputs = &inputs;
    for (const std::string& n : inputs.notices) out << "notice: " << n << "\n";
    out << "calibrating " << cfg.replay.sequence_dir << ": " << inputs.frames.size() << " frame(s), "
        << inputs.frames.front().gray.cols << "x" << inputs.frames.front().gray.rows << ", initial guess from "
        << inputs.initial_guess_source << "\n";

    report.result = est::calib::calibrate_by_mutual_information(inputs.frames, inputs.intrinsics,
                                                                inputs.initial_T_camera_lidar, mi);
    if (report.result.ok()) {
      report.covariance = est::calib::mutual_information_covariance(inputs.frames, inputs.intrinsics,
                                                                    report.result.T_camera_lidar, mi);
    }
    const CalibrationFrameSource& first = inputs.sources.front();
    report.recorded_truth =
        read_recorded_extrinsic_truth(cfg.replay.sequence_dir, to_seconds(first.scan_time) + first.image_offset_s);

    const std::string yaml_path = a.out_dir + "/extrinsic.yaml", overlay_path = a.out_dir + "/overlay.png";
    write_extrinsic_yaml(yaml_path, report);
    write_overlay_png(overlay_path, inputs.frames.front(), inputs.intrinsics, report.result.T_camera_lidar,
                      mi.min_depth_m);

    const est::calib::MutualInformationResult& r = report.result;
    out << "mutual information: " << est::calib::to_string(r.status) << (r.message.empty() ? "" : ": " + r.message)
        << "; " << r.points_used << " points in view, MI " << std::setprecision(4) << r.initial_mutual_information
        << " -> " << r.mutual_information << ", " << r.evaluations << " evaluations\n";
    print_difference(out, "change from the initial guess", r.T_camera_lidar, inputs.initial_T_camera_lidar);
    if (report.recorded_truth) {
      print_difference(out, "error against the recorded truth", r.T_camera_lidar, *report.recorded_truth);
      print_difference(out, "initial error against the recorded truth", inputs.initial_T_camera_lidar,
                       *report.recorded_truth);
    }
    out << "wrote " << yaml_path << " and " << overlay_path << "\n";
    // An estimate on the search box's edge is not a maximum inside the box: MI kept rising that way.
    const est::calib::Vector6 change = est::calib::extrinsic_difference(r.T_camera_lidar, inputs.initial_T_camera_lidar);
    static const char* kAxes[6] = {"tx", "ty", "tz", "rx", "ry", "rz"};
    for (int i = 0; r.ok() && i < 6; ++i) {
      const double limit = i < 3 ? mi.max_translation_offset_m : mi.max_rotation_offset_rad;
      const double final_step =
          i < 3 ? mi.levels.back().final_translation_step_m : mi.levels.back().final_rotation_step_rad;
      if (std::abs(change[i]) >= limit - final_step) {
        err << "deckloc calibrate: warning: " << kAxes[i] << " ended on the edge of the search box (calibration."
            << (i < 3 ? "max_translation_offset_m" : "max_rotation_offset_deg")
            << "): MI still rises beyond it, the estimate is not a maximum inside the box\n";
      }
    }
    if (r.status == est::calib::CalibrationStatus::kIterationLimit) {
      err << "deckloc calibrate: warning: the search stopped at its iteration limit; the estimate may not be the "
             "maximum\n";
    }
    if (!r.ok()) {
      err << "deckloc calibrate: no estimate: " << r.message << " (extrinsic.yaml and overlay.png hold the initial guess)\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    err << "deckloc calibrate: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace deckloc::app
