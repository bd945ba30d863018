#include "estimation/fusion/pose_costs.hpp"

namespace deckloc::est::fusion {
namespace {

using AmbientJacobian = Eigen::Map<Eigen::Matrix<double, 6, kPoseParams, Eigen::RowMajor>>;

// L·J_tangent in the ambient parameters of the block at x.
void write_ambient(const Matrix6d& L_J, const double* x, double* out) {
  Eigen::Matrix<double, 6, kPoseParams, Eigen::RowMajor> minus;
  PoseManifold().MinusJacobian(x, minus.data());
  AmbientJacobian J(out);
  J = L_J * minus;
}

const QuaternionPose kIdentity{};

}  // namespace

QuaternionPose quaternion_pose_of(const double* params) {
  QuaternionPose p;
  p.t = Eigen::Vector3d(params[0], params[1], params[2]);
  p.q = Eigen::Quaterniond(params[6], params[3], params[4], params[5]);
  return p;
}

QuaternionPose quaternion_pose_of(const Eigen::Isometry3d& T) {
  QuaternionPose p;
  p.t = T.translation();
  p.q = Eigen::Quaterniond(T.linear());
  return p;
}

RelativePoseError relative_pose_error(const QuaternionPose& A, const QuaternionPose& B, const QuaternionPose& M) {
  RelativePoseError r;
  const Eigen::Quaterniond &qa = A.q, &qb = B.q, &qm = M.q;
  const Eigen::Matrix3d Ra = qa.toRotationMatrix(), Rb = qb.toRotationMatrix(), Rm = qm.toRotationMatrix();
  const Eigen::Vector3d p = Ra.transpose() * (B.t - A.t);
  // E = q_m⁻¹·c with c = q_a⁻¹·q_b.
  const Eigen::Quaterniond c = qa.conjugate() * qb;
  const Eigen::Quaterniond E = qm.conjugate() * c;
  r.e.head<3>() = Rm.transpose() * (p - M.t);
  r.e.tail<3>() = 2.0 * E.vec();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Translation: R_A' ᵀ = (I − [δθ_a]×)R_Aᵀ and t_A' = t_A + R_A·δt_a give −R_mᵀ and R_mᵀ[p]×;
  // t_B' = t_B + R_B·δt_b gives R_mᵀR_AᵀR_B; B's rotation does not enter.
  r.d_a.setZero();
  r.d_b.setZero();
  r.d_a.topLeftCorner<3, 3>() = -Rm.transpose();
  r.d_a.topRightCorner<3, 3>() = Rm.transpose() * skew(p);
  r.d_b.topLeftCorner<3, 3>() = Rm.transpose() * Ra.transpose() * Rb;
  // Rotation: q_B' = q_B·(1, δθ_b/2) gives vec(E·(0, v)) = (E_w·I + [E_v]×)·v; q_A'⁻¹ =
  // (1, −δθ_a/2)·q_A⁻¹ gives, with m = q_m⁻¹, −[(m_w·I + [m_v]×)(c_w·I − [c_v]×) − m_v·c_vᵀ].
  const Eigen::Vector3d m_v = -qm.vec(), c_v = c.vec();
  const double m_w = qm.w(), c_w = c.w();
  r.d_b.bottomRightCorner<3, 3>() = E.w() * I + skew(E.vec());
  r.d_a.bottomRightCorner<3, 3>() =
      -((m_w * I + skew(m_v)) * (c_w * I - skew(c_v)) - m_v * c_v.transpose());
  return r;
}

bool BetweenCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const RelativePoseError r = relative_pose_error(quaternion_pose_of(parameters[0]), quaternion_pose_of(parameters[1]), M_);
  Eigen::Map<Vector6d> residual(residuals);
  residual = L_ * r.e;
  if (jacobians) {
    if (jacobians[0]) write_ambient(L_ * r.d_a, parameters[0], jacobians[0]);
    if (jacobians[1]) write_ambient(L_ * r.d_b, parameters[1], jacobians[1]);
  }
  return true;
}

bool PosePriorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const RelativePoseError r =
      relative_pose_error(P_, quaternion_pose_of(parameters[0]), kIdentity);
  Eigen::Map<Vector6d> residual(residuals);
  residual = L_ * r.e;
  if (jacobians && jacobians[0]) write_ambient(L_ * r.d_b, parameters[0], jacobians[0]);
  return true;
}

}  // namespace deckloc::est::fusion
