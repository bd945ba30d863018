#include "sim_hal/motion/kinematics.hpp"

namespace deckloc::sim::motion {

// Notation: outer frame b in a has origin p, rotation R, velocity v, acceleration a, body rate w,
// body angular acceleration al; inner frame c in b has q, Q, u, e, r, be (same roles).
//
// Position:  p_ac = p + R q.
// Velocity:  d/dt(R q) = R [w]x q + R u, so      v_ac = v + R (w x q + u).
// Accel.:    differentiate again, using d/dt R = R [w]x once more:
//            a_ac = a + R (w x (w x q + u)) + R (al x q + w x u + e)
//                 = a + R (al x q + w x (w x q) + 2 w x u + e)
//            (Euler, centripetal, Coriolis and relative terms.)
// Rotation:  R_ac = R Q, R_ac^T dR_ac/dt = Q^T R^T (R [w]x Q + R Q [r]x) = [Q^T w + r]x,
//            so                                   w_ac = Q^T w + r.
// Ang. acc.: d/dt Q^T = (Q [r]x)^T = -[r]x Q^T, so
//            al_ac = Q^T al - r x (Q^T w) + be = Q^T al + (Q^T w) x r + be.
Kinematics compose(const Kinematics& a_b, const Kinematics& b_c) {
  const Eigen::Matrix3d R = a_b.T_a_b.linear();
  const Eigen::Matrix3d Q = b_c.T_a_b.linear();
  const Eigen::Vector3d& q = b_c.T_a_b.translation();
  const Eigen::Vector3d& w = a_b.angular_velocity_b;
  const Eigen::Vector3d& al = a_b.angular_acceleration_b;
  const Eigen::Vector3d& u = b_c.velocity_a;

  Kinematics a_c;
  a_c.T_a_b = a_b.T_a_b * b_c.T_a_b;
  a_c.velocity_a = a_b.velocity_a + R * (w.cross(q) + u);
  a_c.acceleration_a = a_b.acceleration_a +
                       R * (al.cross(q) + w.cross(w.cross(q)) + 2.0 * w.cross(u) + b_c.acceleration_a);
  const Eigen::Vector3d outer_rate_in_c = Q.transpose() * w;
  a_c.angular_velocity_b = outer_rate_in_c + b_c.angular_velocity_b;
  a_c.angular_acceleration_b = Q.transpose() * al + outer_rate_in_c.cross(b_c.angular_velocity_b) +
                               b_c.angular_acceleration_b;
  return a_c;
}

Kinematics stationary(const Eigen::Isometry3d& T_a_b) {
  Kinematics k;
  k.T_a_b = T_a_b;
  return k;
}

}  // namespace deckloc::sim::motion
