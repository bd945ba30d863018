// The lidar-on-camera overlay behind report.html's #overlay section.
#include "firmware_app/output/run_report_overlay.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

constexpr int kWidth = 100, kHeight = 80;
constexpr std::uint8_t kGray = 128;

struct Scene {
  hal::ImageBuffer image{kWidth * kHeight};
  hal::CameraInfo camera;
  hal::LidarScan scan;
  Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();

  Scene() {
    image.resize(kWidth, kHeight);
    std::fill(image.data(), image.data() + kWidth * kHeight, kGray);
    camera.width = kWidth;
    camera.height = kHeight;
    camera.fx = camera.fy = 50.0;
    camera.cx = 50.0;
    camera.cy = 40.0;
    // Lidar x forward, y left, z up -> optical z forward, x right, y down.
    T_camera_lidar.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    scan.reserve(8);
  }
  void add(float x, float y, float z) {
    hal::LidarPoint p;
    p.x = x;
    p.y = y;
    p.z = z;
    scan.push_back(p);
  }
};

bool is_gray(const cv::Vec3b& c) { return c[0] == kGray && c[1] == kGray && c[2] == kGray; }

TEST(LidarCameraOverlay, DrawsPointsWhereThePinholePutsThem) {
  Scene s;
  s.add(10, 0, 0);    // straight ahead: principal point (50, 40)
  s.add(10, -2, 1);   // right and up: (50 + 50*2/10, 40 - 50*1/10) = (60, 35)
  s.add(-10, 0, 0);   // behind the camera
  s.add(10, 30, 0);   // in front but far outside the image (left)
  OverlayStats stats;
  const cv::Mat canvas =
      draw_lidar_camera_overlay(s.image, s.camera, s.scan, s.T_camera_lidar, {}, stats);
  EXPECT_EQ(stats.points_in, 4u);
  EXPECT_EQ(stats.points_drawn, 2u);
  EXPECT_FALSE(is_gray(canvas.at<cv::Vec3b>(40, 50)));
  EXPECT_FALSE(is_gray(canvas.at<cv::Vec3b>(35, 60)));
  EXPECT_TRUE(is_gray(canvas.at<cv::Vec3b>(10, 10)));
}

TEST(LidarCameraOverlay, ColoursNearRedAndFarBlue) {
  Scene s;
  s.add(1, 0, 0);
  s.add(100, -80, 0);  // 128 m away, beyond the colour range: blue end
  OverlayStats stats;
  const cv::Mat canvas =
      draw_lidar_camera_overlay(s.image, s.camera, s.scan, s.T_camera_lidar, {}, stats);
  const cv::Vec3b near = canvas.at<cv::Vec3b>(40, 50);  // BGR
  EXPECT_GT(near[2], near[0]);
  const cv::Vec3b far = canvas.at<cv::Vec3b>(40, 90);
  EXPECT_GT(far[0], far[2]);
}

TEST(LidarCameraOverlay, WritesAPngOrSaysWhyNot) {
  test::TempDir dir;
  Scene s;
  s.add(10, 0, 0);
  const std::string path = (dir / "overlay.png").string();
  EXPECT_EQ(write_lidar_camera_overlay(path, s.image, s.camera, s.scan, s.T_camera_lidar), "");
  const cv::Mat back = cv::imread(path);
  EXPECT_EQ(back.cols, kWidth);
  EXPECT_EQ(back.rows, kHeight);
  const std::string bad = (dir / "missing" / "overlay.png").string();
  EXPECT_NE(write_lidar_camera_overlay(bad, s.image, s.camera, s.scan, s.T_camera_lidar), "");
  hal::ImageBuffer empty;
  EXPECT_NE(write_lidar_camera_overlay(path, empty, s.camera, s.scan, s.T_camera_lidar)
                .find("no camera image"),
            std::string::npos);
}

}  // namespace
}  // namespace deckloc::app
