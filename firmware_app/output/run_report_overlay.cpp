#include "firmware_app/output/run_report_overlay.hpp"

#include <algorithm>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace deckloc::app {

cv::Mat draw_lidar_camera_overlay(const hal::ImageBuffer& image, const hal::CameraInfo& camera,
                                  const hal::LidarScan& scan,
                                  const Eigen::Isometry3d& T_camera_lidar,
                                  const LidarCameraOverlayConfig& config, OverlayStats& stats) {
  stats = {};
  stats.points_in = scan.size();
  const cv::Mat gray(image.height(), image.width(), CV_8UC1,
                     const_cast<std::uint8_t*>(image.data()));
  cv::Mat canvas;
  cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  if (image.empty()) return canvas;

  // Points in front of the camera, in the camera frame, with their range for the colour.
  std::vector<cv::Point3d> in_camera;
  std::vector<double> ranges;
  in_camera.reserve(scan.size());
  ranges.reserve(scan.size());
  for (const hal::LidarPoint& p : scan) {
    const Eigen::Vector3d c = T_camera_lidar * Eigen::Vector3d(p.x, p.y, p.z);
    if (c.z() < config.min_depth_m) continue;
    in_camera.emplace_back(c.x(), c.y(), c.z());
    ranges.push_back(c.norm());
  }
  if (in_camera.empty()) return canvas;
  // Points are already in the camera frame: zero rotation and translation, rectified pinhole.
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(in_camera, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), pixels);

  // Colour by range through OpenCV's jet map: 255 (red) near, 0 (blue) at colour_range_m.
  cv::Mat levels(static_cast<int>(ranges.size()), 1, CV_8UC1);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double f = std::clamp(ranges[i] / config.colour_range_m, 0.0, 1.0);
    levels.at<std::uint8_t>(static_cast<int>(i)) = static_cast<std::uint8_t>(255.0 * (1.0 - f));
  }
  cv::Mat colours;
  cv::applyColorMap(levels, colours, cv::COLORMAP_JET);
  const cv::Rect bounds(0, 0, canvas.cols, canvas.rows);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const cv::Point p(cvRound(pixels[i].x), cvRound(pixels[i].y));
    if (!bounds.contains(p)) continue;
    const cv::Vec3b c = colours.at<cv::Vec3b>(static_cast<int>(i));
    cv::circle(canvas, p, config.point_radius_px, cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    ++stats.points_drawn;
  }
  return canvas;
}

std::string write_lidar_camera_overlay(const std::string& path, const hal::ImageBuffer& image,
                                       const hal::CameraInfo& camera, const hal::LidarScan& scan,
                                       const Eigen::Isometry3d& T_camera_lidar,
                                       const LidarCameraOverlayConfig& config,
                                       OverlayStats* stats) {
  if (image.empty()) return path + ": no camera image to draw on";
  try {
    OverlayStats local;
    const cv::Mat canvas =
        draw_lidar_camera_overlay(image, camera, scan, T_camera_lidar, config, local);
    if (stats != nullptr) *stats = local;
    if (!cv::imwrite(path, canvas)) return path + ": cannot write the PNG";
  } catch (const cv::Exception& e) {
    return path + ": " + e.what();
  }
  return {};
}

}  // namespace deckloc::app
