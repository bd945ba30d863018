#pragma once
// Trajectories with known geometry shared by the evaluation tests, and scratch files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <system_error>

#include "estimation/evaluation/trajectory.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::test {

// A curve that turns left and right and climbs a little, heading along its tangent: positions
// span all three axes, so the SE(3) alignment of a copy is unique.
inline est::Trajectory make_curved_trajectory(std::size_t count = 60, double dt_s = 0.1) {
  est::Trajectory trajectory;
  for (std::size_t i = 0; i < count; ++i) {
    const double s = 0.2 * static_cast<double>(i);
    const Eigen::Vector3d position(3.0 * s, 2.0 * std::sin(0.5 * s), 0.3 * std::sin(0.3 * s));
    const double heading = std::atan2(std::cos(0.5 * s), 3.0);  // d(y)/d(s) over d(x)/d(s)
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = est::rotation_from_rpy(0.0, 0.0, heading);
    T.translation() = position;
    trajectory.push_back({dt_s * static_cast<double>(i), T});
  }
  return trajectory;
}

// `length_m` along +x in steps of `spacing_m` (which should divide it), level, facing +x.
inline est::Trajectory make_straight_line(double length_m, double spacing_m, double dt_s) {
  const auto steps = static_cast<std::size_t>(std::lround(length_m / spacing_m));
  est::Trajectory trajectory;
  for (std::size_t i = 0; i <= steps; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = spacing_m * static_cast<double>(i);
    trajectory.push_back({dt_s * static_cast<double>(i), T});
  }
  return trajectory;
}

// A scratch directory unique to this process and test, so parallel runs never collide.
inline std::string scratch_dir() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "deckloc_" + std::to_string(::getpid()) + "_" +
         test->test_suite_name() + "_" + test->name();
}

// A path in scratch_dir(), which is created on first use.
inline std::string scratch_path(const std::string& file_name) {
  std::filesystem::create_directories(scratch_dir());
  return scratch_dir() + "/" + file_name;
}

// Fixture for tests that use scratch_path(): the directory goes when the test ends.
class ScratchFileTest : public ::testing::Test {
 protected:
  void TearDown() override {
    std::error_code ignored;  // a leftover temp directory must not fail the test
    std::filesystem::remove_all(scratch_dir(), ignored);
  }
};

}  // namespace deckloc::test
