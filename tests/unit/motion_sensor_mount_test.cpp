#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim_hal/motion/angles.hpp"
#include "sim_hal/motion/sensor_mount.hpp"

namespace deckloc::sim::motion {
namespace {

Eigen::Isometry3d camera_on_nose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(4.2, 0.035, 1.1);
  T.linear() = Eigen::AngleAxisd(deg_to_rad(5.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

SensorMountConfig shifted_rigid_mount() {
  SensorMountConfig config;
  config.T_B_S_nominal = camera_on_nose();
  config.vibration.rotation_amplitude_deg.setZero();
  config.vibration.translation_amplitude_m.setZero();
  MountShift shift;
  shift.start_time_s = 10.0;
  shift.ramp_duration_s = 0.2;
  shift.translation_m = {0.02, -0.01, 0.005};
  shift.rotation_deg = {0.5, -1.0, 1.5};
  config.shifts = {shift};
  return config;
}

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd dR(a.linear().transpose() * b.linear());
  return (a.translation() - b.translation()).norm() + std::abs(dR.angle());
}

TEST(MotionSensorMount, NominalBeforeShiftAndNominalTimesStepAfterRamp) {
  const SensorMountConfig config = shifted_rigid_mount();
  const SensorMount mount(config);
  const MountShift& shift = config.shifts.front();
  EXPECT_TRUE(mount.T_B_S(0.0).isApprox(config.T_B_S_nominal, 1e-15));
  EXPECT_TRUE(mount.T_B_S(shift.start_time_s).isApprox(config.T_B_S_nominal, 1e-15));
  const Eigen::Isometry3d shifted = config.T_B_S_nominal * SensorMount::shift_step(shift);
  EXPECT_TRUE(mount.T_B_S(shift.start_time_s + shift.ramp_duration_s).isApprox(shifted, 1e-15));
  EXPECT_TRUE(mount.T_B_S(100.0).isApprox(shifted, 1e-15));
}

TEST(MotionSensorMount, ContinuousDuringRamp) {
  const SensorMountConfig config = shifted_rigid_mount();
  const SensorMount mount(config);
  const MountShift& shift = config.shifts.front();
  const double full_step = pose_distance(Eigen::Isometry3d::Identity(), SensorMount::shift_step(shift));
  constexpr double kSampleStep_s = 1e-4;
  // Smoothstep's steepest slope is 1.5 per ramp duration.
  const double max_jump = 1.5 * full_step * kSampleStep_s / shift.ramp_duration_s;
  Eigen::Isometry3d previous = mount.T_B_S(shift.start_time_s - 0.01);
  for (double t = shift.start_time_s - 0.01; t < shift.start_time_s + shift.ramp_duration_s + 0.01;
       t += kSampleStep_s) {
    const Eigen::Isometry3d now = mount.T_B_S(t);
    EXPECT_LE(pose_distance(previous, now), max_jump * (1.0 + 1e-6)) << "t = " << t;
    previous = now;
  }
}

TEST(MotionSensorMount, DefaultVibrationIsTinyAndSeeded) {
  SensorMountConfig config;
  config.T_B_S_nominal = camera_on_nose();
  const SensorMount mount(config);
  const VibrationSpec& spec = config.vibration;
  double max_rotation = 0.0, max_translation = 0.0;
  for (double t = 0.0; t < 2.0; t += 1e-3) {
    const Eigen::Isometry3d offset = config.T_B_S_nominal.inverse() * mount.T_B_S(t);
    max_rotation = std::max(max_rotation, Eigen::AngleAxisd(offset.linear()).angle());
    max_translation = std::max(max_translation, offset.translation().norm());
  }
  EXPECT_GT(max_rotation, 0.0);
  EXPECT_LE(max_rotation, deg_to_rad(spec.rotation_amplitude_deg.norm()) * (1.0 + 1e-6));
  EXPECT_LE(max_translation, spec.translation_amplitude_m.norm() * (1.0 + 1e-9));

  SensorMountConfig other_seed = config;
  other_seed.vibration.seed += 1;
  EXPECT_FALSE(mount.T_B_S(0.5).isApprox(SensorMount(other_seed).T_B_S(0.5), 1e-12));
}

TEST(MotionSensorMount, RejectsZeroRampNamingShift) {
  SensorMountConfig config = shifted_rigid_mount();
  config.shifts.push_back(config.shifts.front());
  config.shifts[1].ramp_duration_s = 0.0;
  try {
    SensorMount mount(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shift 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deckloc::sim::motion
