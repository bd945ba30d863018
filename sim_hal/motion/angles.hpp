#pragma once
// Angle constants and conversions for the motion models. Config structs speak degrees (DESIGN.md:
// degrees only in config and reports); everything inside works in radians.

namespace deckloc::sim::motion {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

constexpr double deg_to_rad(double degrees) { return degrees * (kPi / 180.0); }
constexpr double rad_to_deg(double radians) { return radians * (180.0 / kPi); }

}  // namespace deckloc::sim::motion
