#include <gtest/gtest.h>

#include "sim_hal/sensors/stereo_camera_model.hpp"

namespace deckloc::sim {
namespace {

TEST(SensorsStereoCameraModel, DefaultsAreThePapersRig) {
  const StereoCameraModel camera;
  EXPECT_EQ(camera.width_px, 1920);
  EXPECT_EQ(camera.height_px, 1080);
  EXPECT_DOUBLE_EQ(camera.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(camera.baseline_m, 0.07);
  EXPECT_DOUBLE_EQ(camera.cx_px, 960.0);
  EXPECT_DOUBLE_EQ(camera.cy_px, 540.0);
  EXPECT_NEAR(camera.fx(), 2730.4, 0.1);  // 16 mm / 5.86 um
  EXPECT_DOUBLE_EQ(camera.fy(), camera.fx());
}

TEST(SensorsStereoCameraModel, RightCameraSitsAtPlusBaselineAlongLeftX) {
  const StereoCameraModel camera;
  const Eigen::Isometry3d T = camera.T_left_right();
  EXPECT_TRUE(T.linear().isIdentity());
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.07, 0.0, 0.0)));
  const Eigen::Vector3d p_left(0.4, -0.2, 8.0);
  const Eigen::Vector2d l = camera.project_left(p_left), r = camera.project_right(p_left);
  EXPECT_NEAR(l.x() - r.x(), camera.disparity_px(8.0), 1e-9);
  EXPECT_DOUBLE_EQ(l.y(), r.y());
  // The right projection is the left projection of the point seen from the right camera.
  const Eigen::Vector3d p_right = T.inverse() * p_left;
  EXPECT_NEAR(camera.project_left(p_right).x(), r.x(), 1e-9);
}

TEST(SensorsStereoCameraModel, ValidateNamesTheBadField) {
  StereoCameraModel camera;
  camera.baseline_m = 0.0;
  try {
    camera.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("baseline_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace deckloc::sim
