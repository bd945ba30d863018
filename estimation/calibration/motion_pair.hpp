#pragma once
// One time-aligned pair of relative motions for hand-eye calibration (eq. 1, AX = XB).
//
// With T_Wc_c(t) the camera pose from visual odometry and T_Wl_l(t) the lidar pose from lidar
// odometry (each in its own odometry world), the motions between times t0 < t1 are
//   A = T_Wc_c(t0)^-1 T_Wc_c(t1) = T_c0_c1   (camera optical frame at t0)
//   B = T_Wl_l(t0)^-1 T_Wl_l(t1) = T_l0_l1   (lidar frame at t0).
// Both sensors are rigid on the airframe, T_c_l = X at both times, so
//   T_c0_c1 = T_c0_l0 T_l0_l1 T_l1_c1 = X B X^-1, i.e. A X = X B.
#include <cstdint>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::calib {

struct MotionPair {
  Isometry3 A_camera = Isometry3::Identity();  // T_c0_c1
  Isometry3 B_lidar = Isometry3::Identity();   // T_l0_l1
  std::int64_t t0_ns = 0, t1_ns = 0;           // the span, for reports
};

}  // namespace deckloc::est::calib
