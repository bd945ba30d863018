#pragma once
// The uncertainty fusion reports with each of its poses, one CSV per stream beside its TUM file
// (fused_uncertainty.csv with fused.tum, predicted_uncertainty.csv with predicted.tum):
//   stamp_s,std_x_m,std_y_m,std_z_m,corr_xy,std_yaw_rad,camera_used,lidar_used,coasted
// 1-sigma of the deck-frame position and of the heading, the correlation of x and y (so the
// horizontal ellipse is whole), and which sensors' motions the pose rests on (1 / 0). The stamps
// are the TUM file's, to the same 9 decimals, so a reader pairs the rows with the poses.
#include <fstream>
#include <string>
#include <vector>

#include "estimation/evaluation/covariance_consistency.hpp"
#include "firmware_app/runtime/pipeline_messages.hpp"

namespace deckloc::app {

class PoseUncertaintyCsvWriter {
 public:
  // Creates or truncates `path` and writes the header; throws std::runtime_error naming the file.
  explicit PoseUncertaintyCsvWriter(const std::string& path);
  // A sample without a known quality is not written (the streams that have one always do).
  void append(TimeNs stamp, const PoseQuality& quality);
  // Flushes and closes; throws std::runtime_error naming the file if any write failed.
  void close();

 private:
  std::string path_;
  std::ofstream file_;
};

// Reads a whole file as written above: the header must be the one above, every row must hold its
// nine fields with finite, non-negative standard deviations, a correlation in [-1, 1] and times in
// order. Any violation throws std::runtime_error "FILE:LINE: what: 'text'".
std::vector<est::ReportedPoseUncertainty> read_pose_uncertainty_csv(const std::string& path);

// The uncertainty file that goes with an estimate file of a run (fused.tum ->
// fused_uncertainty.csv); empty for a file that has none.
std::string uncertainty_file_for(const std::string& estimate_file);

}  // namespace deckloc::app
