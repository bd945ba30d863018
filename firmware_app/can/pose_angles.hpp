#pragma once
// Yaw, pitch, roll of a unit quaternion for R = Rz(yaw) * Ry(pitch) * Rx(roll), the convention of
// the config and of DL_PoseAttitude. Radians.
#include <array>
#include <cmath>

namespace deckloc::app::can {

struct YawPitchRoll {
  double yaw = 0, pitch = 0, roll = 0;
};

inline YawPitchRoll yaw_pitch_roll(const std::array<double, 4>& q_xyzw) {
  const double x = q_xyzw[0], y = q_xyzw[1], z = q_xyzw[2], w = q_xyzw[3];
  YawPitchRoll a;
  a.yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  const double s = 2 * (w * y - z * x);
  a.pitch = std::asin(s > 1 ? 1 : (s < -1 ? -1 : s));
  a.roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  return a;
}

// The angle a - b wrapped to (-pi, pi].
inline double angle_difference(double a, double b) {
  double d = std::remainder(a - b, 2 * M_PI);
  if (d <= -M_PI) d += 2 * M_PI;
  return d;
}

}  // namespace deckloc::app::can
