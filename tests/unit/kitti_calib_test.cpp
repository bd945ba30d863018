// calib.txt parsing: the values KITTI tools rely on, and errors that say file, line, key and what.
#include "sim_hal/replay/kitti_calib.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::sim {
namespace {

// The first lines of KITTI odometry sequence 00's calib.txt.
constexpr const char* kSequence00Calib =
    "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n"
    "P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n"
    "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 "
    "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 "
    "9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03 -2.921968648686e-01\n";

KittiCalibration parse(const std::string& text) {
  std::istringstream in(text);
  return parse_kitti_calibration(in, "seq/calib.txt");
}

// Runs the parser and returns its error message ("" if it did not throw).
std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kIdentityP0 = "P0: 500 0 320 0 0 500 240 0 0 0 1 0\n";

TEST(KittiCalib, ParsesIntrinsicsBaselineAndExtrinsicOfSequence00) {
  const KittiCalibration calib = parse(kSequence00Calib);
  const hal::CameraInfo info = calib.camera_info();
  EXPECT_DOUBLE_EQ(info.fx, 718.856);
  EXPECT_DOUBLE_EQ(info.fy, 718.856);
  EXPECT_DOUBLE_EQ(info.cx, 607.1928);
  EXPECT_DOUBLE_EQ(info.cy, 185.2157);
  EXPECT_TRUE(info.has_right);
  EXPECT_NEAR(info.baseline_m, 386.1448 / 718.856, 1e-12);  // 0.537 m, KITTI's stereo baseline
  EXPECT_EQ(info.width, 0);                                 // not in calib.txt

  const std::optional<hal::Pose3> T_camera_lidar = calib.T_camera_lidar();
  ASSERT_TRUE(T_camera_lidar.has_value());
  const Eigen::Isometry3d T = isometry_from_pose(*T_camera_lidar);
  EXPECT_NEAR(T.translation().x(), -1.198459927713e-02, 1e-12);
  EXPECT_NEAR(T.translation().z(), -2.921968648686e-01, 1e-12);
  // Velodyne x (forward) maps to camera z (forward), velodyne y (left) to camera -x.
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitX()).z(), 1.0, 1e-4);
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitY()).x(), -1.0, 1e-4);
  EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0,
              1e-12);
}

TEST(KittiCalib, AcceptsTrVeloToCamBlankLinesCrLfAndUnknownKeys) {
  const KittiCalibration calib = parse(
      "\r\nP0: 500 0 320 0 0 500 240 0 0 0 1 0\r\n"
      "Tr_imu_to_velo: 1 0 0 0 0 1 0 0 0 0 1 0\r\n"
      "Tr_velo_to_cam: 1 0 0 0.5 0 1 0 0 0 0 1 0\r\n");
  EXPECT_FALSE(calib.camera_info().has_right);
  EXPECT_EQ(calib.camera_info().baseline_m, 0.0);
  ASSERT_TRUE(calib.T_camera_lidar().has_value());
  EXPECT_DOUBLE_EQ(calib.T_camera_lidar()->translation[0], 0.5);
}

TEST(KittiCalib, NoTrMeansNoExtrinsic) {
  EXPECT_FALSE(parse(kIdentityP0).T_camera_lidar().has_value());
}

TEST(KittiCalib, WrongCountNamesFileLineKeyAndCounts) {
  const std::string error =
      parse_error(std::string(kIdentityP0) + "P1: 500 0 320 -60 0 500 240 0 0 0 1\n");
  EXPECT_NE(error.find("seq/calib.txt:2:"), std::string::npos) << error;
  EXPECT_NE(error.find("'P1'"), std::string::npos) << error;
  EXPECT_NE(error.find("expected 12 numbers, found 11"), std::string::npos) << error;
}

TEST(KittiCalib, NonNumberNamesTheToken) {
  const std::string error = parse_error("P0: 500 0 320 0 0 5x0 240 0 0 0 1 0\n");
  EXPECT_NE(error.find("seq/calib.txt:1:"), std::string::npos) << error;
  EXPECT_NE(error.find("'P0'"), std::string::npos) << error;
  EXPECT_NE(error.find("'5x0' is not a number"), std::string::npos) << error;
}

TEST(KittiCalib, MissingP0IsAnError) {
  const std::string error = parse_error("P1: 500 0 320 -60 0 500 240 0 0 0 1 0\n");
  EXPECT_NE(error.find("seq/calib.txt"), std::string::npos) << error;
  EXPECT_NE(error.find("missing P0"), std::string::npos) << error;
}

TEST(KittiCalib, RejectsRepeatedKeysLinesWithoutColonAndBadFocalLength) {
  EXPECT_NE(parse_error(std::string(kIdentityP0) + kIdentityP0).find("given twice"),
            std::string::npos);
  EXPECT_NE(parse_error("Tr: 1 0 0 0 0 1 0 0 0 0 1 0\nTr_velo_to_cam: 1 0 0 0 0 1 0 0 0 0 1 0\n")
                .find("given twice"),
            std::string::npos);
  const std::string no_colon = parse_error(std::string(kIdentityP0) + "P1 1 2 3\n");
  EXPECT_NE(no_colon.find("seq/calib.txt:2:"), std::string::npos) << no_colon;
  EXPECT_NE(no_colon.find("KEY: numbers"), std::string::npos) << no_colon;
  EXPECT_NE(parse_error("P0: 0 0 320 0 0 500 240 0 0 0 1 0\n").find("must be positive"),
            std::string::npos);
  EXPECT_NE(parse_error("P0: 500 0 320 0 0 500 240 0 0 0 1 nan\n").find("'nan' is not a number"),
            std::string::npos);
}

TEST(KittiCalib, MissingFileNamesIt) {
  try {
    read_kitti_calibration("/nonexistent/seq/calib.txt");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/seq/calib.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace deckloc::sim
