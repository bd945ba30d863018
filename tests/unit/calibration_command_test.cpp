// `deckloc calibrate` end to end on a one-frame KITTI-layout sequence written from the synthetic
// painted-corner scene (calibration_test_scene.hpp, where MI is known to recover the truth), with
// calib.txt's Tr 10 cm / 3 degrees off; and its errors for missing and corrupt files.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "calibration_test_scene.hpp"
#include "cli_runner.hpp"
#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"
#include "temp_dir.hpp"

namespace deckloc {
namespace {

constexpr double kDeg = M_PI / 180.0;

using Result = test::CliResult;
using test::run_deckloc;

std::string matrix_line(const Eigen::Matrix<double, 3, 4>& m) {
  std::ostringstream s;
  s << std::setprecision(17);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) s << ' ' << m(r, c);
  }
  return s.str();
}

// The painted corner as a KITTI sequence: image_0/000000.png, velodyne/000000.bin, times.txt,
// calib.txt with P0 and Tr = `guess`.
void write_sequence(const std::filesystem::path& dir, const Eigen::Isometry3d& guess) {
  std::filesystem::create_directories(dir / "image_0");
  std::filesystem::create_directories(dir / "velodyne");
  ASSERT_TRUE(cv::imwrite((dir / "image_0/000000.png").string(), test::PaintedCorner::image()));
  std::ofstream bin(dir / "velodyne/000000.bin", std::ios::binary);
  for (const auto& p : test::PaintedCorner::scan()) {
    const float v[4] = {static_cast<float>(p.p_lidar.x()), static_cast<float>(p.p_lidar.y()),
                        static_cast<float>(p.p_lidar.z()), static_cast<float>(p.intensity)};
    bin.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  bin.close();
  std::ofstream(dir / "times.txt") << "0.0\n";
  const auto K = test::PaintedCorner::intrinsics();
  Eigen::Matrix<double, 3, 4> P0 = Eigen::Matrix<double, 3, 4>::Zero();
  P0(0, 0) = K.fx;
  P0(1, 1) = K.fy;
  P0(0, 2) = K.cx;
  P0(1, 2) = K.cy;
  P0(2, 2) = 1.0;
  std::ofstream(dir / "calib.txt") << "P0:" << matrix_line(P0) << "\nTr:" << matrix_line(guess.matrix().topRows<3>())
                                   << "\n";
}

std::string calibrate_args(const test::TempDir& d) {
  return std::string("calibrate --config ") + DECKLOC_SOURCE_DIR + "/config/kitti.yaml --set replay.sequence_dir=" +
         (d / "seq").string() + " --out " + (d / "out").string();
}

Eigen::Isometry3d transform_of(const YAML::Node& n) {
  const auto t = n["translation_m"].as<std::vector<double>>();
  const auto q = n["quaternion_xyzw"].as<std::vector<double>>();
  return est::make_isometry(Eigen::Vector3d(t[0], t[1], t[2]), Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
}

TEST(CalibrateCommand, RecoversThePaintedCornerFromAGuessTenCentimetresThreeDegreesOff) {
  test::TempDir d;
  const Eigen::Isometry3d truth = test::PaintedCorner::true_T_camera_lidar();
  Eigen::Matrix<double, 6, 1> off;
  off << 0.0577, -0.0577, 0.0577, 1.732 * kDeg, 1.732 * kDeg, -1.732 * kDeg;  // 10 cm, 3 degrees
  write_sequence(d / "seq", est::calib::perturbed_extrinsic(truth, off));
  const Result r = run_deckloc(calibrate_args(d));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const YAML::Node y = YAML::LoadFile((d / "out/extrinsic.yaml").string());
  EXPECT_EQ(y["status"].as<std::string>(), "converged");
  const Eigen::Isometry3d estimate = transform_of(y["T_camera_lidar"]);
  const est::calib::Vector6 e = est::calib::extrinsic_difference(estimate, truth);
  std::printf("painted corner via deckloc calibrate: error t [%+.4f %+.4f %+.4f] m r [%+.3f %+.3f %+.3f] deg\n", e[0],
              e[1], e[2], e[3] / kDeg, e[4] / kDeg, e[5] / kDeg);
  // As the library's test on the same scene: within 2 cm and 0.1 degrees per axis.
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT(e.tail<3>().cwiseAbs().maxCoeff(), 0.1 * kDeg);
  // The KITTI Tr line is the same transform.
  std::istringstream tr(y["T_camera_lidar"]["kitti_Tr"].as<std::string>());
  Eigen::Matrix<double, 3, 4> m;
  for (int i = 0; i < 12; ++i) tr >> m(i / 4, i % 4);
  EXPECT_TRUE(m.isApprox(estimate.matrix().topRows<3>(), 1e-9));
  EXPECT_GT(y["points_in_view"].as<int>(), 1000);
  // The overlay is the image's size, in colour, with points drawn in colour on the gray image.
  const cv::Mat overlay = cv::imread((d / "out/overlay.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(overlay.empty());
  EXPECT_EQ(overlay.cols, 640);
  EXPECT_EQ(overlay.rows, 480);
  EXPECT_EQ(overlay.channels(), 3);
  int coloured = 0;
  for (int v = 0; v < overlay.rows; ++v) {
    for (int u = 0; u < overlay.cols; ++u) {
      const cv::Vec3b p = overlay.at<cv::Vec3b>(v, u);
      coloured += p[0] != p[1] || p[1] != p[2];
    }
  }
  EXPECT_GT(coloured, 1000);
}

TEST(CalibrateCommand, NamesMissingAndCorruptFiles) {
  test::TempDir d;
  write_sequence(d / "seq", test::PaintedCorner::true_T_camera_lidar());
  // A scan whose size is not a whole number of points.
  std::ofstream(d / "seq/velodyne/000000.bin", std::ios::binary | std::ios::app) << "x";
  Result r = run_deckloc(calibrate_args(d));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("velodyne/000000.bin"), std::string::npos) << r.err;
  // An image that is not a PNG.
  write_sequence(d / "seq", test::PaintedCorner::true_T_camera_lidar());
  std::ofstream(d / "seq/image_0/000000.png", std::ios::binary | std::ios::trunc) << "not an image";
  r = run_deckloc(calibrate_args(d));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("image_0/000000.png"), std::string::npos) << r.err;
  // No lidar at all.
  write_sequence(d / "seq", test::PaintedCorner::true_T_camera_lidar());
  std::filesystem::remove_all(d / "seq/velodyne");
  r = run_deckloc(calibrate_args(d));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("velodyne"), std::string::npos) << r.err;
  // No calib.txt.
  std::filesystem::remove(d / "seq/calib.txt");
  r = run_deckloc(calibrate_args(d));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("calib.txt"), std::string::npos) << r.err;
  // No sequence given.
  r = run_deckloc(std::string("calibrate --config ") + DECKLOC_SOURCE_DIR + "/config/kitti.yaml --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("replay.sequence_dir"), std::string::npos) << r.err;
}

TEST(CalibrateCommand, RefusesWhenTheGuessLeavesTooFewPointsInView) {
  test::TempDir d;
  // Tr pointing the lidar's points behind the camera: nothing projects.
  Eigen::Isometry3d away = test::PaintedCorner::true_T_camera_lidar();
  away.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix() * away.linear();
  write_sequence(d / "seq", away);
  const Result r = run_deckloc(calibrate_args(d));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no estimate"), std::string::npos) << r.err;
  const YAML::Node y = YAML::LoadFile((d / "out/extrinsic.yaml").string());
  EXPECT_EQ(y["status"].as<std::string>(), "too few projected points");
  EXPECT_TRUE(std::filesystem::exists(d / "out/overlay.png"));
}

}  // namespace
}  // namespace deckloc
