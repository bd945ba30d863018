#include "estimation/fusion/sliding_window_graph.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "estimation/fusion/deck_contact_factor.hpp"

namespace deckloc::est::fusion {
namespace {

// Added to an information diagonal that is not positive definite (a direction no factor
// observes), so that factorisations exist; small against every real information.
constexpr double kRegularisation = 1e-9;
constexpr int kOffsetSlot0 = 1;  // slot of sensor 0's offset in the prior

// JᵀJ and Jᵀr of every residual of `problem` at the current parameter values, over `blocks` in
// that order (the Jacobian is in the manifolds' tangent spaces).
bool information_of(ceres::Problem& problem, const std::vector<double*>& blocks, Eigen::MatrixXd& H,
                    Eigen::VectorXd& g) {
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  std::vector<double> residuals;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(eval, nullptr, &residuals, nullptr, &J)) return false;
  H = Eigen::MatrixXd::Zero(J.num_cols, J.num_cols);
  g = Eigen::VectorXd::Zero(J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int a = J.rows[r]; a < J.rows[r + 1]; ++a) {
      g(J.cols[a]) += J.values[a] * residuals[static_cast<std::size_t>(r)];
      for (int b = J.rows[r]; b < J.rows[r + 1]; ++b) H(J.cols[a], J.cols[b]) += J.values[a] * J.values[b];
    }
  }
  return true;
}

// Eliminates the 6 variables at `k` from the Gaussian ½xᵀHx + gᵀx (Schur complement); their
// rows and columns become zero.
template <typename M, typename V>
void eliminate(M& H, V& g, int k) {
  Matrix6d Hkk = H.template block<6, 6>(k, k);
  Hkk.diagonal().array() += kRegularisation;
  const Eigen::LDLT<Matrix6d> ldlt(Hkk);
  const Eigen::MatrixXd Hxk = H.middleCols(k, 6);
  const Eigen::VectorXd gk = g.segment(k, 6);
  H -= Hxk * ldlt.solve(Hxk.transpose());
  g -= Hxk * ldlt.solve(gk);
  H.middleRows(k, 6).setZero();
  H.middleCols(k, 6).setZero();
  g.segment(k, 6).setZero();
}

}  // namespace

SlidingWindowGraph::SlidingWindowGraph(const FusionConfig& config)
    : config_(config), nodes_(static_cast<std::size_t>(std::max(config.window_nodes, 2))) {
  factors_.reserve(nodes_.size() * kFactorsPerNode);
  pose_factors_.reserve(nodes_.size() * kOffsetCount);
}

NodeId SlidingWindowGraph::start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance) {
  count_ = 1;
  oldest_ = 0;
  factors_.clear();
  pose_factors_.clear();
  for (Offset& o : offsets_) o.open = false;
  node(0).stamp_s = stamp_s;
  pose_to_params(pose, node(0).params);
  deck_height_m_ = pose.translation().z();
  prior_H_.setZero();
  prior_g_.setZero();
  prior_H_.topLeftCorner<6, 6>() = (0.5 * (covariance + covariance.transpose())).inverse();
  std::copy(node(0).params, node(0).params + kPoseParams, prior_points_);
  latest_covariance_ = covariance;
  return 0;
}

NodeId SlidingWindowGraph::add_node(double stamp_s, const Eigen::Isometry3d& guess) {
  if (count_ == nodes_.size()) marginalise_oldest();
  const NodeId id = oldest_ + static_cast<NodeId>(count_);
  ++count_;
  node(id).stamp_s = stamp_s;
  pose_to_params(guess, node(id).params);
  return id;
}

NodeId SlidingWindowGraph::node_at(double stamp_s, double tolerance_s) const {
  for (NodeId id = latest(); count_ > 0 && id >= oldest_; --id) {
    if (std::abs(stamp_of(id) - stamp_s) <= tolerance_s) return id;
  }
  return -1;
}

bool SlidingWindowGraph::add_between(NodeId from, NodeId to, const Eigen::Isometry3d& measured,
                                     const Matrix6d& covariance) {
  if (!contains(from) || !contains(to) || from >= to) return false;
  if (factors_.size() == factors_.capacity()) return false;
  factors_.push_back(Factor{from, to, measured, sqrt_information_of(covariance, kRegularisation)});
  return true;
}

void SlidingWindowGraph::open_offset(int s, const Eigen::Isometry3d& guess, const Matrix6d& covariance) {
  if (offset_open(s)) close_offset(s);
  Offset& o = offsets_[static_cast<std::size_t>(s)];
  o.open = true;
  pose_to_params(guess, o.params);
  const int k = 6 * (kOffsetSlot0 + s);
  prior_H_.block<6, 6>(k, k) = (0.5 * (covariance + covariance.transpose())).inverse();
  prior_g_.segment<6>(k).setZero();
  std::copy(o.params, o.params + kPoseParams, prior_points_ + kPoseParams * (kOffsetSlot0 + s));
}

void SlidingWindowGraph::close_offset(int s) {
  if (!offset_open(s)) return;
  eliminate(prior_H_, prior_g_, 6 * (kOffsetSlot0 + s));
  pose_factors_.erase(std::remove_if(pose_factors_.begin(), pose_factors_.end(),
                                     [s](const PoseFactor& f) { return f.sensor == s; }),
                      pose_factors_.end());
  offsets_[static_cast<std::size_t>(s)].open = false;
}

void SlidingWindowGraph::inflate_offset(int s, const Matrix6d& covariance) {
  if (!offset_open(s)) return;
  // The offset x_k becomes x_k' = x_k ⊞ w, w ~ N(0, Q); eliminating x_k from the prior joined
  // with that link leaves, with M = H_kk + Q⁻¹:
  //   H_aa' = H_aa − H_ak M⁻¹ H_ka,  H_ak' = H_ak M⁻¹ Q⁻¹,  H_kk' = Q⁻¹ − Q⁻¹ M⁻¹ Q⁻¹,
  //   g_a' = g_a − H_ak M⁻¹ g_k,     g_k' = Q⁻¹ M⁻¹ g_k,
  // which needs no inverse of the prior itself (it may be singular along unobserved directions).
  const int k = 6 * (kOffsetSlot0 + s);
  Matrix6d Q = 0.5 * (covariance + covariance.transpose());
  Q.diagonal().array() += kRegularisation;
  const Matrix6d Q_inv = Q.inverse();
  const Matrix6d M = prior_H_.block<6, 6>(k, k) + Q_inv;
  const Eigen::LDLT<Matrix6d> M_ldlt(M);
  Eigen::MatrixXd H_xk = prior_H_.middleCols(k, 6);
  H_xk.middleRows(k, 6).setZero();  // H_ak over the other slots only
  const Eigen::VectorXd g_k = prior_g_.segment<6>(k);
  const Eigen::MatrixXd Minv_Hkx = M_ldlt.solve(H_xk.transpose());
  const Vector6d Minv_gk = M_ldlt.solve(g_k);
  const Matrix6d Minv_Qinv = M_ldlt.solve(Q_inv);
  PriorSlots H = prior_H_;
  PriorSlotVector g = prior_g_;
  H -= H_xk * Minv_Hkx;
  g -= H_xk * Minv_gk;
  const Eigen::MatrixXd cross = H_xk * Minv_Qinv;
  H.middleCols(k, 6) = cross;
  H.middleRows(k, 6) = cross.transpose();
  H.block<6, 6>(k, k) = Q_inv - Q_inv * Minv_Qinv;
  g.segment<6>(k) = Q_inv * Minv_gk;
  prior_H_ = 0.5 * (H + H.transpose());
  prior_g_ = g;
}

bool SlidingWindowGraph::add_pose(int s, NodeId id, const Eigen::Isometry3d& Z, const Matrix6d& covariance) {
  if (!offset_open(s) || !contains(id)) return false;
  if (pose_factors_.size() == pose_factors_.capacity()) return false;
  pose_factors_.push_back(PoseFactor{s, id, Z, sqrt_information_of(covariance, kRegularisation)});
  return true;
}

int SlidingWindowGraph::open_slots(int* slots) const {
  int n = 0;
  slots[n++] = 0;
  for (int s = 0; s < kOffsetCount; ++s) {
    if (offset_open(s)) slots[n++] = kOffsetSlot0 + s;
  }
  return n;
}

double* SlidingWindowGraph::slot_params(int slot) {
  return slot == 0 ? node(oldest_).params : offsets_[static_cast<std::size_t>(slot - kOffsetSlot0)].params;
}

void SlidingWindowGraph::add_prior_residual(ceres::Problem& problem) {
  int slots[kMaxPriorBlocks];
  const int n = open_slots(slots);
  PriorMatrix H(6 * n, 6 * n);
  PriorVector g(6 * n);
  double points[kPoseParams * kMaxPriorBlocks];
  std::vector<double*> blocks;
  for (int a = 0; a < n; ++a) {
    g.segment<6>(6 * a) = prior_g_.segment<6>(6 * slots[a]);
    for (int b = 0; b < n; ++b) H.block<6, 6>(6 * a, 6 * b) = prior_H_.block<6, 6>(6 * slots[a], 6 * slots[b]);
    std::copy(prior_points_ + kPoseParams * slots[a], prior_points_ + kPoseParams * (slots[a] + 1),
              points + kPoseParams * a);
    blocks.push_back(slot_params(slots[a]));
  }
  // ½δᵀHδ + gᵀδ = ½‖Uδ + U⁻ᵀg‖² + const with H = UᵀU (U = Lᵀ of the Cholesky factor).
  H.diagonal().array() += kRegularisation;
  const Eigen::LLT<PriorMatrix> llt(H);
  const PriorMatrix U = llt.matrixU();
  const PriorVector r0 = llt.matrixL().solve(g);
  problem.AddResidualBlock(linearised_prior(n, points, U, r0), nullptr, blocks);
}

void SlidingWindowGraph::marginalise_oldest() {
  const NodeId o = oldest_, next = oldest_ + 1;
  // Everything that touches the oldest node, linearised at the current estimate over
  // [oldest, next, open offsets]; the oldest node is then eliminated.
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<double*> blocks = {node(o).params, node(next).params};
  for (Offset& off : offsets_) {
    if (off.open) blocks.push_back(off.params);
  }
  for (double* b : blocks) problem.AddParameterBlock(b, kPoseParams, &manifold_);
  add_prior_residual(problem);
  for (const Factor& f : factors_) {
    if (f.from == o && f.to == next) {
      problem.AddResidualBlock(BetweenFactor::create(f.measured, f.sqrt_information), nullptr, node(o).params,
                               node(next).params);
    }
  }
  if (config_.deck_contact.enabled) {
    problem.AddResidualBlock(DeckContactFactor::create(deck_height_m_, config_.deck_contact), nullptr, node(o).params);
  }
  for (const PoseFactor& f : pose_factors_) {
    if (f.node != o) continue;
    problem.AddResidualBlock(OdometryFramePoseFactor::create(f.Z, f.sqrt_information), nullptr,
                             offsets_[static_cast<std::size_t>(f.sensor)].params, node(o).params);
  }
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  prior_H_.setZero();
  prior_g_.setZero();
  if (information_of(problem, blocks, H, g)) {
    eliminate(H, g, 0);
    // Columns of `blocks` after the oldest: next (slot 0), then the open offsets by sensor.
    int column_slot[kMaxPriorBlocks + 1] = {-1, 0};
    int n = 2;
    for (int s = 0; s < kOffsetCount; ++s) {
      if (offset_open(s)) column_slot[n++] = kOffsetSlot0 + s;
    }
    for (int a = 1; a < n; ++a) {
      prior_g_.segment<6>(6 * column_slot[a]) = g.segment<6>(6 * a);
      for (int b = 1; b < n; ++b) {
        prior_H_.block<6, 6>(6 * column_slot[a], 6 * column_slot[b]) = H.block<6, 6>(6 * a, 6 * b);
      }
    }
  }
  std::copy(node(next).params, node(next).params + kPoseParams, prior_points_);
  for (int s = 0; s < kOffsetCount; ++s) {
    const Offset& off = offsets_[static_cast<std::size_t>(s)];
    if (off.open) std::copy(off.params, off.params + kPoseParams, prior_points_ + kPoseParams * (kOffsetSlot0 + s));
  }
  factors_.erase(std::remove_if(factors_.begin(), factors_.end(), [o](const Factor& f) { return f.from == o; }),
                 factors_.end());
  pose_factors_.erase(
      std::remove_if(pose_factors_.begin(), pose_factors_.end(), [o](const PoseFactor& f) { return f.node == o; }),
      pose_factors_.end());
  ++oldest_;
  --count_;
}

GraphSolveSummary SlidingWindowGraph::solve() {
  GraphSolveSummary summary;
  if (count_ == 0) return summary;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  // Offsets first and the latest node last: its covariance is the last block below.
  std::vector<double*> blocks;
  for (Offset& off : offsets_) {
    if (off.open) blocks.push_back(off.params);
  }
  for (NodeId id = oldest_; id <= latest(); ++id) blocks.push_back(node(id).params);
  for (double* b : blocks) problem.AddParameterBlock(b, kPoseParams, &manifold_);
  add_prior_residual(problem);
  for (const Factor& f : factors_) {
    problem.AddResidualBlock(BetweenFactor::create(f.measured, f.sqrt_information), nullptr, node(f.from).params,
                             node(f.to).params);
  }
  for (const PoseFactor& f : pose_factors_) {
    problem.AddResidualBlock(OdometryFramePoseFactor::create(f.Z, f.sqrt_information), nullptr,
                             offsets_[static_cast<std::size_t>(f.sensor)].params, node(f.node).params);
  }
  if (config_.deck_contact.enabled) {
    for (NodeId id = oldest_; id <= latest(); ++id) {
      problem.AddResidualBlock(DeckContactFactor::create(deck_height_m_, config_.deck_contact), nullptr, node(id).params);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.converged = s.termination_type == ceres::CONVERGENCE;
  summary.final_cost = s.final_cost;
  // The latest node's marginal covariance: the inverse of the information JᵀJ at the solution,
  // its last 6x6 block. Dense: the window is small, and this costs less than Ceres' own
  // covariance estimation on it.
  Eigen::MatrixXd information;
  Eigen::VectorXd gradient;
  if (information_of(problem, blocks, information, gradient)) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(information);
    if (ldlt.info() == Eigen::Success) {
      const Eigen::Index n = information.cols();
      Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(n, 6);
      unit.bottomRows<6>().setIdentity();
      const Eigen::MatrixXd columns = ldlt.solve(unit);
      latest_covariance_ = columns.bottomRows<6>();
      latest_covariance_ = 0.5 * (latest_covariance_ + latest_covariance_.transpose()).eval();
      summary.covariance_ok = latest_covariance_.allFinite();
    }
  }
  return summary;
}

}  // namespace deckloc::est::fusion
