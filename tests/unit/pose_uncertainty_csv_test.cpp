// fused_uncertainty.csv / predicted_uncertainty.csv: what is written reads back as the horizontal
// covariance and heading variance it came from, and a damaged file is refused naming its line.
#include "firmware_app/output/pose_uncertainty_csv.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

PoseQuality quality(double sxx, double sxy, double syy, double yaw_var) {
  PoseQuality q;
  q.known = true;
  q.position_covariance = {sxx, sxy, 0.0, syy, 0.0, 0.0004};
  q.yaw_variance = yaw_var;
  q.camera_used = true;
  q.lidar_used = false;
  return q;
}

std::string error_reading(const std::string& path) {
  try {
    read_pose_uncertainty_csv(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PoseUncertaintyCsv, WhatIsWrittenReadsBackAndUnknownQualitiesAreNotWritten) {
  test::TempDir dir;
  const std::string path = (dir / "fused_uncertainty.csv").string();
  PoseUncertaintyCsvWriter w(path);
  w.append(from_seconds(0.1), quality(0.0004, 0.0001, 0.0009, 1e-6));
  w.append(from_seconds(0.15), PoseQuality{});  // no quality: no row
  w.append(from_seconds(0.2), quality(0.01, -0.002, 0.0025, 4e-6));
  w.close();
  const auto rows = read_pose_uncertainty_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].t, 0.1);
  EXPECT_NEAR(rows[0].horizontal_covariance(0, 0), 0.0004, 1e-9);
  EXPECT_NEAR(rows[0].horizontal_covariance(0, 1), 0.0001, 1e-9);
  EXPECT_NEAR(rows[0].horizontal_covariance(1, 0), 0.0001, 1e-9);
  EXPECT_NEAR(rows[0].horizontal_covariance(1, 1), 0.0009, 1e-9);
  EXPECT_NEAR(rows[0].yaw_variance, 1e-6, 1e-11);
  EXPECT_NEAR(rows[1].horizontal_covariance(0, 1), -0.002, 1e-8);
  std::ifstream f(path);
  std::string header, row;
  std::getline(f, header);
  std::getline(f, row);
  EXPECT_EQ(header,
            "stamp_s,std_x_m,std_y_m,std_z_m,corr_xy,std_yaw_rad,camera_used,lidar_used,coasted");
  EXPECT_EQ(row, "0.100000000,0.02,0.03,0.02,0.166667,0.001,1,0,0");
}

TEST(PoseUncertaintyCsv, ADamagedFileIsRefusedNamingItsLine) {
  test::TempDir dir;
  const auto with = [&dir](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const std::string header =
      "stamp_s,std_x_m,std_y_m,std_z_m,corr_xy,std_yaw_rad,camera_used,lidar_used,coasted\n";
  const std::string good = "0.1,0.02,0.03,0.02,0.1,0.001,1,1,0\n";
  EXPECT_NE(error_reading(with("h.csv", "t,x\n" + good)).find("h.csv:1: expected the header"),
            std::string::npos);
  EXPECT_NE(
      error_reading(with("n.csv", header + good + "0.2,0.02,0.03\n")).find("n.csv:3: expected 9"),
      std::string::npos);
  EXPECT_NE(error_reading(with("s.csv", header + "0.1,-0.02,0.03,0.02,0.1,0.001,1,1,0\n"))
                .find("s.csv:2: a standard deviation"),
            std::string::npos);
  EXPECT_NE(error_reading(with("c.csv", header + "0.1,0.02,0.03,0.02,1.5,0.001,1,1,0\n"))
                .find("corr_xy outside"),
            std::string::npos);
  EXPECT_NE(error_reading(with("b.csv", header + "0.1,0.02,0.03,0.02,0.1,0.001,2,1,0\n"))
                .find("are 0 or 1"),
            std::string::npos);
  EXPECT_NE(error_reading(with("x.csv", header + "0.1,0.02,abc,0.02,0.1,0.001,1,1,0\n"))
                .find("field 3 is not"),
            std::string::npos);
  EXPECT_NE(error_reading(with("t.csv", header + good + "0.05,0.02,0.03,0.02,0.1,0.001,1,1,0\n"))
                .find("time goes backwards"),
            std::string::npos);
  EXPECT_NE(error_reading((dir / "absent.csv").string()).find("absent.csv: cannot open"),
            std::string::npos);
  EXPECT_EQ(error_reading(with("ok.csv", header + good)), "no error");
}

TEST(PoseUncertaintyCsv, EachEstimateFileHasItsUncertaintyFileOrNone) {
  EXPECT_EQ(uncertainty_file_for("fused.tum"), "fused_uncertainty.csv");
  EXPECT_EQ(uncertainty_file_for("predicted.tum"), "predicted_uncertainty.csv");
  EXPECT_EQ(uncertainty_file_for("lo.tum"), "");
}

}  // namespace
}  // namespace deckloc::app
