#pragma once
// The fixed-lag factor graph: at most `window_nodes` poses T_deck_body at node stamps, between
// factors among them, and one prior on the oldest node. When a node is added to a full window the
// oldest node is marginalised: the prior moves to the next node, its covariance the old prior's
// propagated through the factors between the two (the Schur complement of a chain link); factors
// from the old node to later nodes are dropped (their information is lost, which errs on the
// side of a larger covariance). Nodes and factors live in storage allocated at construction.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

using NodeId = std::int64_t;

struct GraphSolveSummary {
  int iterations = 0;
  bool converged = false;
  bool covariance_ok = false;
  double final_cost = 0;
};

class SlidingWindowGraph {
 public:
  // Factors per node the storage is sized for: visual, lidar scan, lidar map, coast.
  static constexpr int kFactorsPerNode = 4;

  explicit SlidingWindowGraph(const FusionConfig& config);

  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  std::size_t capacity() const { return nodes_.size(); }
  std::size_t factor_count() const { return factors_.size(); }
  std::size_t factor_capacity() const { return factors_.capacity(); }

  // The first node, with the prior that fixes the gauge.
  NodeId start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance);
  // A new latest node (later than the latest), initialised at `guess`; marginalises the oldest
  // node first when the window is full.
  NodeId add_node(double stamp_s, const Eigen::Isometry3d& guess);
  // The node whose stamp is within `tolerance_s` of `stamp_s`, or -1.
  NodeId node_at(double stamp_s, double tolerance_s) const;
  // A between factor T_from_to with its covariance; false when a node has left the window or the
  // factor storage is full (the caller reports it).
  bool add_between(NodeId from, NodeId to, const Eigen::Isometry3d& measured, const Matrix6d& covariance);

  GraphSolveSummary solve();

  NodeId oldest() const { return oldest_; }
  NodeId latest() const { return oldest_ + static_cast<NodeId>(count_) - 1; }
  bool contains(NodeId id) const { return count_ > 0 && id >= oldest_ && id <= latest(); }
  double stamp_of(NodeId id) const { return node(id).stamp_s; }
  Eigen::Isometry3d pose_of(NodeId id) const { return params_to_pose(node(id).params); }
  // The latest node's covariance from the last solve (right perturbation, body frame).
  const Matrix6d& latest_covariance() const { return latest_covariance_; }

 private:
  struct Node {
    double stamp_s = 0;
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
  };
  struct Factor {
    NodeId from = 0, to = 0;
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
    Matrix6d sqrt_information = Matrix6d::Identity();
    Matrix6d information = Matrix6d::Identity();
  };

  Node& node(NodeId id) { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  void marginalise_oldest();

  FusionConfig config_;
  std::vector<Node> nodes_;
  std::size_t count_ = 0;
  NodeId oldest_ = 0;
  std::vector<Factor> factors_;
  Eigen::Isometry3d prior_mean_ = Eigen::Isometry3d::Identity();
  Matrix6d prior_covariance_ = Matrix6d::Identity();
  Matrix6d latest_covariance_ = Matrix6d::Identity();
  PoseManifold manifold_;
};

}  // namespace deckloc::est::fusion
