#pragma once
// Plain geometric values carried by HAL messages. The HAL deliberately avoids Eigen so that a
// driver can be written against it with nothing but the standard library; estimation/ converts.
#include <array>

namespace deckloc::hal {

// Rigid transform T_a_b: maps points expressed in frame b to frame a (DESIGN.md, Conventions).
struct Pose3 {
  std::array<double, 3> translation{0.0, 0.0, 0.0};
  std::array<double, 4> quaternion_xyzw{0.0, 0.0, 0.0, 1.0};  // unit quaternion
};

}  // namespace deckloc::hal
