#pragma once
// The fixed-lag factor graph: at most `window_nodes` poses T_deck_body at node stamps, one offset
// O_s = T_deck_odometry per sensor whose trajectory is in use (odometry_frame_factors.hpp), pose
// factors tying each sensor's trajectory to the nodes, between factors among nodes (coasting on
// the motion model), and one linearised prior over the oldest node and the live offsets.
//
// When a node is added to a full window the oldest node is marginalised properly: the prior and
// every factor on the oldest node are linearised at the current estimate and the node is
// eliminated (Schur complement), which leaves a joint prior over the next node and the offsets —
// so what the window forgets still ties the sensors' frames to the past. The offsets then take
// the drift their odometries accumulate (inflate_offset). With deck contact on, every node also
// has a deck contact factor (deck_contact_factor.hpp). Storage is allocated at construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace ceres {
class Problem;
}

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/odometry_frame_factors.hpp"
#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

using NodeId = std::int64_t;
inline constexpr int kOffsetCount = 2;  // one per sensor (fusion_types.hpp Sensor)

struct GraphSolveSummary {
  int iterations = 0;
  bool converged = false;
  bool covariance_ok = false;
  double final_cost = 0;
};

class SlidingWindowGraph {
 public:
  // Between factors per node the storage is sized for (coasting, lidar motions over intervals).
  static constexpr int kFactorsPerNode = 4;

  explicit SlidingWindowGraph(const FusionConfig& config);

  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  std::size_t capacity() const { return nodes_.size(); }
  std::size_t factor_count() const { return factors_.size() + pose_factors_.size(); }
  std::size_t factor_capacity() const { return factors_.capacity() + pose_factors_.capacity(); }

  // The first node, with the prior that fixes the gauge. Closes every offset.
  NodeId start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance);
  // A new latest node (later than the latest), initialised at `guess`; marginalises the oldest
  // node first when the window is full.
  NodeId add_node(double stamp_s, const Eigen::Isometry3d& guess);
  // The node whose stamp is within `tolerance_s` of `stamp_s`, or -1.
  NodeId node_at(double stamp_s, double tolerance_s) const;
  // A between factor T_from_to with its covariance; false when a node has left the window or the
  // factor storage is full (the caller reports it).
  bool add_between(NodeId from, NodeId to, const Eigen::Isometry3d& measured, const Matrix6d& covariance);

  // Sensor `s` starts a new trajectory: its offset starts at `guess` with `covariance` (its
  // tangent: right perturbation of T_deck_odometry), independent of everything else. An offset
  // already open is closed first (close_offset).
  void open_offset(int s, const Eigen::Isometry3d& guess, const Matrix6d& covariance);
  // Ends sensor `s`'s trajectory: its pose factors leave the window and its offset is
  // marginalised out of the prior (what it told about the oldest node stays).
  void close_offset(int s);
  bool offset_open(int s) const { return offsets_[static_cast<std::size_t>(s)].open; }
  Eigen::Isometry3d offset_of(int s) const { return params_to_pose(offsets_[static_cast<std::size_t>(s)].params); }
  // Adds process noise `covariance` (the offset's tangent) to what the prior knows of the offset:
  // the drift of that odometry since the last call.
  void inflate_offset(int s, const Matrix6d& covariance);
  // Sensor `s`'s trajectory pose Z = T_odometry_body at `node` with its white-noise covariance
  // (body frame); false when the offset is not open, the node has left the window, or the storage
  // is full.
  bool add_pose(int s, NodeId node, const Eigen::Isometry3d& Z, const Matrix6d& covariance);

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
  struct Offset {
    bool open = false;
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
  };
  struct Factor {
    NodeId from = 0, to = 0;
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
    Matrix6d sqrt_information = Matrix6d::Identity();
  };
  struct PoseFactor {
    int sensor = 0;
    NodeId node = 0;
    Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
    Matrix6d sqrt_information = Matrix6d::Identity();
  };

  Node& node(NodeId id) { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  void marginalise_oldest();
  // The prior has fixed slots: 0 the oldest node, 1 + s sensor s's offset; a closed offset's rows
  // and columns are zero. The open slots, in order, are the blocks its residual spans.
  int open_slots(int* slots) const;
  double* slot_params(int slot);
  void add_prior_residual(ceres::Problem& problem);

  FusionConfig config_;
  std::vector<Node> nodes_;
  std::size_t count_ = 0;
  NodeId oldest_ = 0;
  std::array<Offset, kOffsetCount> offsets_{};
  std::vector<Factor> factors_;
  std::vector<PoseFactor> pose_factors_;
  // The linearised prior: ½δᵀHδ + gᵀδ with δ the tangent at the slots' linearisation points.
  double prior_points_[kPoseParams * kMaxPriorBlocks] = {};
  PriorSlots prior_H_ = PriorSlots::Zero();
  PriorSlotVector prior_g_ = PriorSlotVector::Zero();
  Matrix6d latest_covariance_ = Matrix6d::Identity();
  PoseManifold manifold_;
  double deck_height_m_ = 0;  // the first node's height: the deck contact factors' reference
};

}  // namespace deckloc::est::fusion
