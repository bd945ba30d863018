#pragma once
// calib.txt of a KITTI odometry sequence: projection matrices of the rectified cameras
// ("P0: 12 numbers" ... "P3:") and the velodyne-to-cam0 transform ("Tr:", or "Tr_velo_to_cam:" as
// in the raw-data calibration files). Unknown keys (e.g. Tr_imu_to_velo) are ignored.
#include <istream>
#include <optional>
#include <string>

#include "hal/devices.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {

struct KittiCalibration {
  // Rectified projection matrices, 3x4 row-major. P1 = K [I | -b x] for the right camera.
  KittiMatrix3x4 P0{};
  std::optional<KittiMatrix3x4> P1, P2, P3;
  std::optional<KittiMatrix3x4> Tr;  // maps velodyne points into cam0 (T_cam0_velo)

  // Intrinsics of the rectified stereo pair: fx, fy, cx, cy from P0; baseline -P1(0,3)/P1(0,0)
  // when P1 is present (has_right then true). Width and height are 0: calib.txt does not hold
  // them.
  hal::CameraInfo camera_info() const;
  // T_camera_lidar (camera = cam0 optical frame) from Tr, when calib.txt has it.
  std::optional<hal::Pose3> T_camera_lidar() const;
};

// Parses calib.txt text. Throws std::runtime_error "SOURCE:LINE: key 'K': what is wrong" for a
// line that is not "KEY: numbers", a wrong count of numbers, a token that is not a number, a
// repeated key or a non-positive focal length, and "SOURCE: missing P0" when P0 is absent.
KittiCalibration parse_kitti_calibration(std::istream& in, const std::string& source_name);

// Reads and parses the file; throws "PATH: cannot open file" when it cannot be read.
KittiCalibration read_kitti_calibration(const std::string& path);

}  // namespace deckloc::sim
