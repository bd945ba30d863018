#include "estimation/fusion/sliding_window_graph.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

#include "estimation/fusion/deck_contact_factor.hpp"
#include "estimation/fusion/pose_costs.hpp"

namespace deckloc::est::fusion {
namespace {

// Added to an information diagonal that is not positive definite (a direction no factor
// observes), so that factorisations exist; small against every real information.
constexpr double kRegularisation = 1e-9;
constexpr int kSensorPoseSlot0 = 1;  // slot of sensor 0's pose (at the oldest node) in the prior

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

// JᵀJ of every residual of `problem` at the current parameter values over `blocks`, sparse.
bool sparse_information_of(ceres::Problem& problem, const std::vector<double*>& blocks,
                           Eigen::SparseMatrix<double>& H) {
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eval, nullptr, nullptr, nullptr, &crs)) return false;
  Eigen::SparseMatrix<double, Eigen::RowMajor> J(crs.num_rows, crs.num_cols);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int a = crs.rows[r]; a < crs.rows[r + 1]; ++a) entries.emplace_back(r, crs.cols[a], crs.values[a]);
  }
  J.setFromTriplets(entries.begin(), entries.end());
  H = (J.transpose() * J).pruned();
  for (int i = 0; i < H.cols(); ++i) H.coeffRef(i, i) += kRegularisation;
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
}

std::size_t SlidingWindowGraph::factor_count() const {
  std::size_t n = factors_.size();
  for (NodeId id = oldest_; count_ > 0 && id <= latest(); ++id) {
    for (const SensorPose& f : node(id).sensor_poses) n += static_cast<std::size_t>(f.has_pose) + static_cast<std::size_t>(f.linked);
  }
  return n;
}

NodeId SlidingWindowGraph::start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance) {
  count_ = 1;
  oldest_ = 0;
  factors_.clear();
  node(0) = Node{};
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
  node(id) = Node{};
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

bool SlidingWindowGraph::open_trajectory(int s, NodeId at, const Eigen::Isometry3d& guess, const Matrix6d& covariance) {
  if (!contains(at)) return false;
  SensorPose& f = node(at).sensor_poses[static_cast<std::size_t>(s)];
  const int k = 6 * (kSensorPoseSlot0 + s);
  if (at == oldest_ && f.present) eliminate(prior_H_, prior_g_, k);  // the replaced pose's share of the prior
  // A pose after this node that walked from the replaced one walks from it no more.
  if (contains(at + 1)) node(at + 1).sensor_poses[static_cast<std::size_t>(s)].linked = false;
  f = SensorPose{};
  f.present = true;
  f.has_opening = true;
  f.opening = guess;
  f.opening_sqrt_information = sqrt_information_of(covariance, kRegularisation);
  pose_to_params(guess, f.params);
  if (at == oldest_) std::copy(f.params, f.params + kPoseParams, prior_points_ + kPoseParams * (kSensorPoseSlot0 + s));
  return true;
}

bool SlidingWindowGraph::add_pose(int s, NodeId id, const Eigen::Isometry3d& Z, const Matrix6d& covariance,
                                  const Matrix6d& walk_covariance) {
  if (!contains(id)) return false;
  SensorPose& f = node(id).sensor_poses[static_cast<std::size_t>(s)];
  if (!f.present) {
    // A new pose along the trajectory: it walks from the previous node's, and starts there.
    if (!has_sensor_pose(s, id - 1)) return false;
    const SensorPose& before = node(id - 1).sensor_poses[static_cast<std::size_t>(s)];
    f = SensorPose{};
    f.present = true;
    f.linked = true;
    f.motion = before.Z.inverse() * Z;
    f.walk_sqrt_information = sqrt_information_of(walk_covariance, kRegularisation);
    pose_to_params(params_to_pose(before.params) * f.motion, f.params);
  }
  f.has_pose = true;
  f.Z = Z;
  f.pose_sqrt_information = sqrt_information_of(covariance, kRegularisation);
  return true;
}

int SlidingWindowGraph::open_slots(int* slots) const {
  int n = 0;
  slots[n++] = 0;
  for (int s = 0; s < kSensorPosesPerNode; ++s) {
    if (node(oldest_).sensor_poses[static_cast<std::size_t>(s)].present) slots[n++] = kSensorPoseSlot0 + s;
  }
  return n;
}

double* SlidingWindowGraph::slot_params(int slot) {
  Node& o = node(oldest_);
  return slot == 0 ? o.params : o.sensor_poses[static_cast<std::size_t>(slot - kSensorPoseSlot0)].params;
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

void SlidingWindowGraph::add_node_residuals(ceres::Problem& problem, NodeId id) {
  Node& n = node(id);
  for (std::size_t s = 0; s < n.sensor_poses.size(); ++s) {
    SensorPose& f = n.sensor_poses[s];
    if (!f.present) continue;
    if (f.has_pose) {
      problem.AddResidualBlock(new BetweenCost(Eigen::Isometry3d::Identity(), f.pose_sqrt_information), nullptr, f.params,
                               n.params);
    }
    if (f.has_opening) {
      problem.AddResidualBlock(new PosePriorCost(f.opening, f.opening_sqrt_information), nullptr, f.params);
    }
    if (f.linked && contains(id - 1)) {
      problem.AddResidualBlock(new BetweenCost(f.motion, f.walk_sqrt_information), nullptr,
                               node(id - 1).sensor_poses[s].params, f.params);
    }
  }
  if (config_.deck_contact.enabled) {
    problem.AddResidualBlock(DeckContactFactor::create(deck_height_m_, config_.deck_contact), nullptr, n.params);
  }
}

void SlidingWindowGraph::marginalise_oldest() {
  const NodeId o = oldest_, next = oldest_ + 1;
  // Everything that touches the oldest node or its sensor poses, linearised at the current
  // estimate over [oldest, its sensor poses, next, its sensor poses]; the oldest node and its
  // sensor poses are then eliminated.
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<double*> blocks = {node(o).params};
  for (SensorPose& f : node(o).sensor_poses) {
    if (f.present) blocks.push_back(f.params);
  }
  const int eliminated = static_cast<int>(blocks.size());
  int column_slot[2 * (1 + kSensorPosesPerNode)];
  int columns = eliminated;
  blocks.push_back(node(next).params);
  column_slot[columns++] = 0;
  for (int s = 0; s < kSensorPosesPerNode; ++s) {
    SensorPose& f = node(next).sensor_poses[static_cast<std::size_t>(s)];
    if (!f.present) continue;
    blocks.push_back(f.params);
    column_slot[columns++] = kSensorPoseSlot0 + s;
  }
  for (double* b : blocks) problem.AddParameterBlock(b, kPoseParams, &manifold_);
  add_prior_residual(problem);
  for (const Factor& f : factors_) {
    if (f.from == o && f.to == next) {
      problem.AddResidualBlock(new BetweenCost(f.measured, f.sqrt_information), nullptr, node(o).params,
                               node(next).params);
    }
  }
  add_node_residuals(problem, o);
  for (std::size_t s = 0; s < node(next).sensor_poses.size(); ++s) {
    SensorPose& f = node(next).sensor_poses[s];
    if (f.present && f.linked) {
      problem.AddResidualBlock(new BetweenCost(f.motion, f.walk_sqrt_information), nullptr,
                               node(o).sensor_poses[s].params, f.params);
    }
  }
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  prior_H_.setZero();
  prior_g_.setZero();
  if (information_of(problem, blocks, H, g)) {
    for (int b = 0; b < eliminated; ++b) eliminate(H, g, 6 * b);
    for (int a = eliminated; a < columns; ++a) {
      prior_g_.segment<6>(6 * column_slot[a]) = g.segment<6>(6 * a);
      for (int b = eliminated; b < columns; ++b) {
        prior_H_.block<6, 6>(6 * column_slot[a], 6 * column_slot[b]) = H.block<6, 6>(6 * a, 6 * b);
      }
    }
  }
  std::copy(node(next).params, node(next).params + kPoseParams, prior_points_);
  for (int s = 0; s < kSensorPosesPerNode; ++s) {
    SensorPose& f = node(next).sensor_poses[static_cast<std::size_t>(s)];
    if (!f.present) continue;
    std::copy(f.params, f.params + kPoseParams, prior_points_ + kPoseParams * (kSensorPoseSlot0 + s));
    f.linked = false;  // its walk from the oldest node's pose is in the prior now
  }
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
  // In time order, each node's sensor poses before it, so that the information is banded; the latest
  // node is then the last block, whose covariance is wanted below.
  std::vector<double*> blocks;
  for (NodeId id = oldest_; id <= latest(); ++id) {
    for (SensorPose& f : node(id).sensor_poses) {
      if (f.present) blocks.push_back(f.params);
    }
    blocks.push_back(node(id).params);
  }
  for (double* b : blocks) problem.AddParameterBlock(b, kPoseParams, &manifold_);
  add_prior_residual(problem);
  for (const Factor& f : factors_) {
    problem.AddResidualBlock(new BetweenCost(f.measured, f.sqrt_information), nullptr, node(f.from).params,
                             node(f.to).params);
  }
  for (NodeId id = oldest_; id <= latest(); ++id) add_node_residuals(problem, id);
  ceres::Solver::Options options;
  // Sparse: the window couples each node only with its neighbours and its own sensor poses; with
  // three blocks per node the dense solver took 8 ms per update at 10 nodes (bench_fusion).
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.converged = s.termination_type == ceres::CONVERGENCE;
  summary.final_cost = s.final_cost;
  // The latest node's marginal covariance: the last 6x6 block of the inverse of the information
  // JᵀJ at the solution, from a sparse factorisation in the banded order above (cheaper than
  // Ceres' own covariance estimation on a window this small).
  Eigen::SparseMatrix<double> information;
  if (sparse_information_of(problem, blocks, information)) {
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(information);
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
