#pragma once
// What `deckloc calibrate` writes: extrinsic.yaml (the estimate, its KITTI Tr line, how it was
// obtained and how well MI determines each axis) and overlay.png (the lidar points coloured by
// intensity on the image, projected with the estimate, for a person to judge at a glance).
#include <optional>
#include <string>

#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "firmware_app/commands/calibrate_command_inputs.hpp"

namespace deckloc::app {

struct CalibrationReport {
  std::string sequence_dir;
  const CalibrationInputs* inputs = nullptr;
  est::calib::MutualInformationResult result;
  est::calib::Matrix6 covariance = est::calib::Matrix6::Identity();  // of [dt, dw], MI curvature
  // The simulator's recorded true extrinsic near the first frame, when the sequence has one
  // (extrinsic_truth.csv): evaluation only, never an input of the estimate.
  std::optional<est::Isometry3> recorded_truth;
};

// The true extrinsic in <sequence_dir>/extrinsic_truth.csv nearest to `t_s`; nullopt when there is
// no such file. Throws std::runtime_error naming the file and line when it is malformed.
std::optional<est::Isometry3> read_recorded_extrinsic_truth(const std::string& sequence_dir, double t_s);

// Throws std::runtime_error naming the file when it cannot be written.
void write_extrinsic_yaml(const std::string& path, const CalibrationReport& report);

// `frame` of the inputs with its points projected by T_camera_lidar, radius scaled with the
// image width. Throws std::runtime_error naming the file when it cannot be written.
void write_overlay_png(const std::string& path, const est::calib::CalibrationFrame& frame,
                       const est::calib::PinholeIntrinsics& K, const est::Isometry3& T_camera_lidar,
                       double min_depth_m);

}  // namespace deckloc::app
