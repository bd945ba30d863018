#pragma once
// What `deckloc calibrate` reads from a KITTI-layout sequence: the frames for the MI calibration
// (lidar scans, each with the left image nearest in time), the rectified intrinsics (P0) and the
// initial guess (Tr).
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/calibration/calibration_frame.hpp"
#include "estimation/geometry/rigid_transform.hpp"
#include "hal/time.hpp"

namespace deckloc::app {

struct CalibrationFrameSource {
  std::string scan_file, image_file;
  TimeNs scan_time = 0;         // the scan's entry in its times file
  double image_offset_s = 0.0;  // image time - scan time
};

struct CalibrationInputs {
  std::vector<est::calib::CalibrationFrame> frames;
  std::vector<CalibrationFrameSource> sources;  // one per frame
  est::calib::PinholeIntrinsics intrinsics;
  est::Isometry3 initial_T_camera_lidar = est::Isometry3::Identity();
  std::string initial_guess_source;  // "calib.txt Tr" or the config's sensor mounts
  std::vector<std::string> notices;  // things the user should know (no Tr, a far-off image, ...)
};

// Reads up to `max_frames` scans spread evenly over the sequence, each with the image_0 frame
// nearest to its time. `fallback_T_camera_lidar` is the guess when calib.txt has no Tr. Throws
// std::runtime_error with a one-line message naming the file when the sequence, an image or a scan
// cannot be read, or when the sequence has no image_0/ or no velodyne/.
CalibrationInputs read_calibration_inputs(const std::string& sequence_dir, int max_frames,
                                          const est::Isometry3& fallback_T_camera_lidar);

}  // namespace deckloc::app
