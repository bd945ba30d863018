#include "estimation/calibration/mutual_information_calibration.hpp"

#include <limits>
#include <utility>

#include "estimation/calibration/mutual_information_objective.hpp"
#include "estimation/calibration/pattern_search.hpp"

namespace deckloc::est::calib {

// Chosen by measurement (RelWithDebInfo, one core, loaded 2-core machine):
// - Synthetic painted corner (7171 points, 640x480; tests/unit/calibration_test_scene.hpp), starts
//   5-10 cm / 2-3 degrees off: these two levels return to within 2.0 cm and 0.10 degrees per axis
//   (MI 0.957-0.962 against 0.966 at the truth) in 100-175 polls, 0.2-0.4 s. The fine level alone
//   never leaves the start (MI 0.017 against 0.966): the unblurred MI peak is a few pixels wide
//   and 3 degrees is ~26 px. A third, coarser level (blur 16 px) changed nothing; 16 fine bins or
//   half the smoothing moved the result by < 0.5 cm.
// - Deck simulator, one nominal frame (~250 points in view): no setting tried meets issue 6's
//   2 cm / 0.3 degrees - the MI maximum itself is away from the truth there (see the simulated-
//   frame test in tests/unit/calibration_mutual_information_test.cpp). Without the search box of
//   MutualInformationConfig the coarse level walked metres away.
// A compass search was kept over Nelder-Mead for being deterministic and axis-aligned (a stuck
// axis is visible in the result); Nelder-Mead was not measured.
std::vector<SearchLevel> default_search_levels() {
  SearchLevel coarse;
  coarse.image_blur_sigma_px = 8.0;
  coarse.histogram.intensity_bins = 16;
  coarse.histogram.gray_bins = 16;
  coarse.histogram.smoothing_sigma_bins = 1.0;
  coarse.initial_translation_step_m = 0.08;
  coarse.initial_rotation_step_rad = 0.02;
  coarse.final_translation_step_m = 0.005;
  coarse.final_rotation_step_rad = 0.001;

  SearchLevel fine;
  fine.image_blur_sigma_px = 1.0;
  fine.histogram.intensity_bins = 32;
  fine.histogram.gray_bins = 32;
  fine.histogram.smoothing_sigma_bins = 1.0;
  fine.initial_translation_step_m = 0.01;
  fine.initial_rotation_step_rad = 0.002;
  fine.final_translation_step_m = 0.001;
  fine.final_rotation_step_rad = 0.0001;
  return {coarse, fine};
}

const char* to_string(CalibrationStatus s) {
  switch (s) {
    case CalibrationStatus::kConverged: return "converged";
    case CalibrationStatus::kIterationLimit: return "iteration limit";
    case CalibrationStatus::kTooFewPoints: return "too few projected points";
    case CalibrationStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

Isometry3 perturbed_extrinsic(const Isometry3& T0, const Eigen::Matrix<double, 6, 1>& x) {
  Isometry3 T = Isometry3::Identity();
  const Eigen::Vector3d w = x.tail<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d dR =
      angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  T.linear() = dR * T0.linear();
  T.translation() = T0.translation() + x.head<3>();
  return T;
}

namespace {

MutualInformationResult refused(CalibrationStatus status, std::string message, const Isometry3& T) {
  MutualInformationResult r;
  r.status = status;
  r.message = std::move(message);
  r.T_camera_lidar = T;
  return r;
}

Vector6 steps(double translation_m, double rotation_rad) {
  Vector6 s;
  s << translation_m, translation_m, translation_m, rotation_rad, rotation_rad, rotation_rad;
  return s;
}

}  // namespace

MutualInformationResult calibrate_by_mutual_information(const std::vector<CalibrationFrame>& frames,
                                                        const PinholeIntrinsics& intrinsics,
                                                        const Isometry3& initial_T_camera_lidar,
                                                        const MutualInformationConfig& config) {
  const Isometry3& T0 = initial_T_camera_lidar;
  if (frames.empty()) return refused(CalibrationStatus::kInvalidInput, "no frames", T0);
  if (!intrinsics.valid()) return refused(CalibrationStatus::kInvalidInput, "intrinsics fx, fy must be > 0", T0);
  if (config.levels.empty()) return refused(CalibrationStatus::kInvalidInput, "no search levels", T0);
  for (const CalibrationFrame& f : frames) {
    if (f.gray.type() != CV_8UC1 || f.gray.cols < 2 || f.gray.rows < 2) {
      return refused(CalibrationStatus::kInvalidInput, "images must be 8-bit gray, at least 2x2", T0);
    }
  }

  const SearchLevel& finest = config.levels.back();
  MutualInformationObjective final_objective(frames, intrinsics, finest.histogram,
                                             finest.image_blur_sigma_px, config.min_depth_m, config.max_range_m);
  const MutualInformationValue at_start = final_objective.evaluate(T0);
  if (at_start.projected_points < config.min_projected_points) {
    MutualInformationResult r = refused(
        CalibrationStatus::kTooFewPoints,
        std::to_string(at_start.projected_points) + " points project into the image(s) with the initial guess, " +
            std::to_string(config.min_projected_points) + " needed",
        T0);
    r.points_used = at_start.projected_points;
    return r;
  }

  MutualInformationResult r;
  r.initial_mutual_information = at_start.mutual_information;
  r.status = CalibrationStatus::kConverged;
  Vector6 x = Vector6::Zero();
  for (const SearchLevel& level : config.levels) {
    MutualInformationObjective objective(frames, intrinsics, level.histogram, level.image_blur_sigma_px,
                                         config.min_depth_m, config.max_range_m);
    // A candidate that leaves too few points in view is not a calibration: never taken.
    auto mi = [&](const Vector6& candidate) {
      if ((candidate.head<3>().array().abs() > config.max_translation_offset_m).any() ||
          (candidate.tail<3>().array().abs() > config.max_rotation_offset_rad).any()) {
        return -std::numeric_limits<double>::infinity();
      }
      const MutualInformationValue v = objective.evaluate(perturbed_extrinsic(T0, candidate));
      return v.projected_points < config.min_projected_points ? -std::numeric_limits<double>::infinity()
                                                              : v.mutual_information;
    };
    const PatternSearchResult s = maximise_by_pattern_search(
        mi, x, steps(level.initial_translation_step_m, level.initial_rotation_step_rad),
        steps(level.final_translation_step_m, level.final_rotation_step_rad), config.search);
    x = s.x;
    r.iterations += s.iterations;
    r.evaluations += s.evaluations;
    if (!s.converged) r.status = CalibrationStatus::kIterationLimit;
  }
  r.T_camera_lidar = perturbed_extrinsic(T0, x);
  const MutualInformationValue at_end = final_objective.evaluate(r.T_camera_lidar);
  r.mutual_information = at_end.mutual_information;
  r.points_used = at_end.projected_points;
  return r;
}

}  // namespace deckloc::est::calib
