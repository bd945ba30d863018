#pragma once
// Deskew with the gyro's rotation within the sweep (beyond the paper's constant-velocity deskew,
// deskew.hpp). The airframe rocks on its gear at 1-5 Hz; within one 0.1 s sweep its roll and pitch
// rates change and even reverse, which a constant velocity over the sweep cannot follow. The
// constant-velocity deskew leaves the sweep bent, and the registration then fits an attitude
// between those of the sweep's parts: on `nominal` the lidar odometry's roll and pitch followed the
// shake with a gain of 0.63-0.68 (the visual odometry's: 0.99-1.0), which tilted the live
// calibration's hand-eye rotation (at 20 s: 0.47 / 0.25 / 0.67 degrees off about the camera's
// x / y / z; 0.36 / 0.06 / -0.08 with the gyro's deskew).
//
// Rotation: the gyro's, integrated from the sweep's start, at kKnots knots over the sweep and
// slerped between them. The gyro turns with the ship as well, and the deck is what the lidar
// sees: the rotation the gyro adds to the deck-relative one over a sweep (the ship's, up to ~0.1
// degrees per sweep in the moderate sea, ~0.25 in the rough one, nearly constant over a sweep)
// comes off as a correction spread evenly over the sweep, the caller's estimate of it (the lidar
// odometry's: the gyro against its solved motions, in the deck's plane, smoothed). Translation
// of the lidar's origin: the rotation's lever arm from the IMU's origin plus the IMU origin's
// displacement at constant velocity, fitted to the sweep's motion (prediction or solved). With
// T_{I L} the lidar's mount on the IMU (rotation R_IL, position r_IL), R_I(tau) the IMU's rotation
// since the sweep's start, C the correction over one sweep and s = tau / T:
//   R(tau) = R_IL^T R_I(tau) R_IL C^s,
//   t(tau) = lever(tau) + s (t_motion - lever(T)),  lever(tau) = (R(tau) - I) R_IL^T r_IL,
// so that tau = T gives `motion`'s translation.
#include <array>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/feature_set.hpp"
#include "estimation/lidar_odometry/inertial_prediction.hpp"

namespace deckloc::est::lo {

class InertialSweepProfile {
 public:
  // 21 knots: 5 ms apart over a 0.1 s sweep, half the period of a 100 Hz IMU's samples, so the
  // profile holds every sample's change of rate.
  static constexpr int kKnots = 21;

  // The IMU's rotation over [start_s, start_s + duration_s], expressed for the lidar at
  // T_imu_lidar. False (and not valid()) when the samples do not cover the sweep.
  bool build(const InertialSamples& samples, double start_s, double duration_s,
             const Eigen::Isometry3d& T_imu_lidar, double max_gap_s);
  bool valid() const { return valid_; }
  void invalidate() { valid_ = false; }

  // T_{L(0) L(s T)} for s in [0, 1] (clamped), given the sweep's whole motion T_{L(0) L(T)} for
  // the translation and the correction C of the gyro's rotation over one sweep.
  Eigen::Isometry3d at(double s, const Eigen::Isometry3d& motion,
                       const Eigen::Quaterniond& correction = Eigen::Quaterniond::Identity()) const;
  // The same, given constant_velocity_translation(motion, correction) computed once per sweep.
  Eigen::Isometry3d at(double s, const Eigen::Vector3d& constant_velocity,
                       const Eigen::Quaterniond& correction) const;
  // t_motion - lever(T): the translation over the sweep the IMU origin's constant velocity makes.
  Eigen::Vector3d constant_velocity_translation(const Eigen::Isometry3d& motion,
                                                const Eigen::Quaterniond& correction) const;
  // R_IL^T R_I(T) R_IL: the gyro's rotation over the whole sweep, in the lidar's axes.
  const Eigen::Quaterniond& sweep_rotation() const { return rotation_[kKnots - 1]; }

 private:
  std::array<Eigen::Quaterniond, kKnots> rotation_;           // R_IL^T R_I(tau_k) R_IL
  Eigen::Vector3d lidar_position_ = Eigen::Vector3d::Zero();  // R_IL^T r_IL
  bool valid_ = false;
};

// p = T_{L(0) L(tau)} * raw for every feature, T from the profile (which must be valid).
void deskew(FeatureSet& set, const InertialSweepProfile& profile, const Eigen::Isometry3d& motion,
            const Eigen::Quaterniond& correction, double duration_s);

}  // namespace deckloc::est::lo
