#pragma once
// The picture behind report.html's #overlay section: one lidar scan's points projected into the
// left camera image through an extrinsic, written as overlay.png in the run directory (the report
// embeds it). It is a separate piece so the service can decide when to take the snapshot (e.g. the
// first frame+scan pair at or after a configured time) without the report knowing the pipeline:
// the caller copies one frame and one scan out of its pools and calls write_lidar_camera_overlay.
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "hal/devices.hpp"
#include "hal/messages.hpp"

namespace deckloc::app {

struct LidarCameraOverlayConfig {
  // Points closer to the camera plane than this are behind it or too near to place, metres.
  double min_depth_m = 0.3;
  // Range that maps to the far end of the colour scale (beyond: the far colour), metres. 60 m
  // spans the deck from the aircraft to the bow/stern.
  double colour_range_m = 60.0;
  // Radius of each drawn point, pixels: 2 is visible in the report at 960x540 and still keeps
  // neighbouring rings (1 degree apart, ~9 px at the half-size 16 mm lens) apart.
  int point_radius_px = 2;
};

struct OverlayStats {
  std::size_t points_in = 0;      // points of the scan
  std::size_t points_drawn = 0;   // projected inside the image
};

// Returns the gray image as BGR with the scan's points drawn on it, coloured by range (near red,
// far blue). T_camera_lidar maps lidar points into the camera's optical frame.
cv::Mat draw_lidar_camera_overlay(const hal::ImageBuffer& image, const hal::CameraInfo& camera,
                                  const hal::LidarScan& scan,
                                  const Eigen::Isometry3d& T_camera_lidar,
                                  const LidarCameraOverlayConfig& config, OverlayStats& stats);

// Draws as above and writes the PNG to `path` (overlay.png of the run directory). Returns an
// empty string on success, else what failed (names the path); never throws.
std::string write_lidar_camera_overlay(const std::string& path, const hal::ImageBuffer& image,
                                       const hal::CameraInfo& camera, const hal::LidarScan& scan,
                                       const Eigen::Isometry3d& T_camera_lidar,
                                       const LidarCameraOverlayConfig& config = {},
                                       OverlayStats* stats = nullptr);

}  // namespace deckloc::app
