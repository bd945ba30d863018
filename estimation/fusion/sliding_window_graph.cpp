#include "estimation/fusion/sliding_window_graph.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

namespace deckloc::est::fusion {
namespace {

// Added to an information or covariance diagonal that is not positive definite (a direction no
// factor observes), so inverses exist; small against every real variance and information.
constexpr double kRegularisation = 1e-9;

}  // namespace

SlidingWindowGraph::SlidingWindowGraph(const FusionConfig& config)
    : config_(config), nodes_(static_cast<std::size_t>(std::max(config.window_nodes, 2))) {
  factors_.reserve(nodes_.size() * kFactorsPerNode);
}

NodeId SlidingWindowGraph::start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance) {
  count_ = 1;
  oldest_ = 0;
  factors_.clear();
  node(0).stamp_s = stamp_s;
  pose_to_params(pose, node(0).params);
  prior_mean_ = pose;
  prior_covariance_ = covariance;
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
  Factor f;
  f.from = from;
  f.to = to;
  f.measured = measured;
  f.sqrt_information = sqrt_information_of(covariance, kRegularisation);
  f.information = f.sqrt_information.transpose() * f.sqrt_information;
  factors_.push_back(f);
  return true;
}

void SlidingWindowGraph::marginalise_oldest() {
  const NodeId o = oldest_, next = oldest_ + 1;
  // The chain link o -> next: every factor between the two is a measurement of the same motion, so
  // their information adds; the new prior is the old one carried across that motion.
  Matrix6d link_information = Matrix6d::Zero();
  for (const Factor& f : factors_) {
    if (f.from == o && f.to == next) link_information += f.information;
  }
  link_information.diagonal().array() += kRegularisation;
  const Matrix6d link_covariance = link_information.inverse();
  const Eigen::Isometry3d T_o_next = pose_of(o).inverse() * pose_of(next);
  prior_covariance_ = compose_covariance(prior_covariance_, T_o_next, link_covariance);
  prior_mean_ = pose_of(next);
  factors_.erase(std::remove_if(factors_.begin(), factors_.end(), [o](const Factor& f) { return f.from == o; }),
                 factors_.end());
  ++oldest_;
  --count_;
}

GraphSolveSummary SlidingWindowGraph::solve() {
  GraphSolveSummary summary;
  if (count_ == 0) return summary;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (NodeId id = oldest_; id <= latest(); ++id) {
    problem.AddParameterBlock(node(id).params, kPoseParams, &manifold_);
  }
  problem.AddResidualBlock(PriorFactor::create(prior_mean_, sqrt_information_of(prior_covariance_, kRegularisation)),
                           nullptr, node(oldest_).params);
  for (const Factor& f : factors_) {
    problem.AddResidualBlock(BetweenFactor::create(f.measured, f.sqrt_information), nullptr, node(f.from).params,
                             node(f.to).params);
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

  // The latest node's marginal covariance: the inverse of the information JᵀJ at the solution
  // (the Jacobian is in the manifold's tangent space), its last 6x6 block. Dense: the window is
  // small, and this costs less than Ceres' own covariance estimation on it.
  ceres::Problem::EvaluateOptions eval;
  for (NodeId id = oldest_; id <= latest(); ++id) eval.parameter_blocks.push_back(node(id).params);
  ceres::CRSMatrix jacobian;
  if (problem.Evaluate(eval, nullptr, nullptr, nullptr, &jacobian)) {
    const int n = jacobian.num_cols;
    Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
    for (int r = 0; r < jacobian.num_rows; ++r) {
      for (int a = jacobian.rows[r]; a < jacobian.rows[r + 1]; ++a) {
        for (int b = jacobian.rows[r]; b < jacobian.rows[r + 1]; ++b) {
          information(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
        }
      }
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(information);
    if (ldlt.info() == Eigen::Success) {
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
