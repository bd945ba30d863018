#pragma once
// The fixed-lag factor graph: at most `window_nodes` poses T_deck_body at node stamps; at each
// node, one frame O = T_deck_odometry per sensor whose trajectory passes through it
// (odometry_frame_factors.hpp); pose factors tying each sensor's trajectory to the nodes through
// those frames, walk factors from each frame to the next along a trajectory, between factors
// among nodes (coasting on the motion model, a degenerate lidar's motion), and one linearised
// prior over the oldest node and its frames.
//
// When a node is added to a full window the oldest node is marginalised properly: the prior and
// every factor on the oldest node or its frames are linearised at the current estimate and those
// are eliminated (Schur complement), which leaves a joint prior over the next node and its frames
// — so what the window forgets still ties the sensors' frames to the past. With deck contact on,
// every node also has a deck contact factor (deck_contact_factor.hpp). Storage is allocated at
// construction.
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
inline constexpr int kFramesPerNode = 2;  // one odometry frame per sensor (fusion_types.hpp Sensor)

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
  // Between factors, and the pose and walk factors of the frames (two per frame).
  std::size_t factor_count() const;
  std::size_t factor_capacity() const { return factors_.capacity() + 2 * kFramesPerNode * nodes_.size(); }

  // The first node, with the prior that fixes the gauge. Ends every trajectory.
  NodeId start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance);
  // A new latest node (later than the latest), initialised at `guess`; marginalises the oldest
  // node first when the window is full.
  NodeId add_node(double stamp_s, const Eigen::Isometry3d& guess);
  // The node whose stamp is within `tolerance_s` of `stamp_s`, or -1.
  NodeId node_at(double stamp_s, double tolerance_s) const;
  // A between factor T_from_to with its covariance; false when a node has left the window or the
  // factor storage is full (the caller reports it).
  bool add_between(NodeId from, NodeId to, const Eigen::Isometry3d& measured, const Matrix6d& covariance);

  // Sensor `s` starts a new trajectory at node `at`: its frame there starts at `guess` with a
  // prior of `covariance` (its tangent: right perturbation of T_deck_odometry), tied to no frame
  // before. A frame `s` already has at `at` is replaced (what the prior knew of it is dropped).
  // False when the node has left the window.
  bool open_trajectory(int s, NodeId at, const Eigen::Isometry3d& guess, const Matrix6d& covariance);
  // Sensor `s`'s trajectory pose Z = T_odometry_body at `node` with its white-noise covariance
  // (body frame). At the node its trajectory was opened at, that frame takes the pose; at a later
  // node the trajectory must have a frame at the node before, and the node's new frame follows
  // that one by a random walk of `walk_covariance` (the odometry's drift over the interval, body
  // frame at `node`). False when that frame is missing or the node has left the window.
  bool add_pose(int s, NodeId node, const Eigen::Isometry3d& Z, const Matrix6d& covariance,
                const Matrix6d& walk_covariance);
  bool has_frame(int s, NodeId id) const { return contains(id) && node(id).frames[static_cast<std::size_t>(s)].present; }
  Eigen::Isometry3d frame_of(int s, NodeId id) const {
    return params_to_pose(node(id).frames[static_cast<std::size_t>(s)].params);
  }

  GraphSolveSummary solve();

  NodeId oldest() const { return oldest_; }
  NodeId latest() const { return oldest_ + static_cast<NodeId>(count_) - 1; }
  bool contains(NodeId id) const { return count_ > 0 && id >= oldest_ && id <= latest(); }
  double stamp_of(NodeId id) const { return node(id).stamp_s; }
  Eigen::Isometry3d pose_of(NodeId id) const { return params_to_pose(node(id).params); }
  // The latest node's covariance from the last solve (right perturbation, body frame).
  const Matrix6d& latest_covariance() const { return latest_covariance_; }

 private:
  // Sensor s's odometry frame at a node, with the factors that belong to it.
  struct Frame {
    bool present = false;
    bool has_pose = false;
    bool linked = false;      // a walk factor from the previous node's frame (not once that is marginalised)
    bool has_opening = false;  // the prior it was opened with
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
    Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
    Matrix6d pose_sqrt_information = Matrix6d::Identity();
    Matrix6d walk_sqrt_information = Matrix6d::Identity();
    Eigen::Isometry3d opening = Eigen::Isometry3d::Identity();
    Matrix6d opening_sqrt_information = Matrix6d::Identity();
  };
  struct Node {
    double stamp_s = 0;
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
    std::array<Frame, kFramesPerNode> frames{};
  };
  struct Factor {
    NodeId from = 0, to = 0;
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
    Matrix6d sqrt_information = Matrix6d::Identity();
  };

  Node& node(NodeId id) { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  void marginalise_oldest();
  // The prior has fixed slots: 0 the oldest node, 1 + s sensor s's frame at it; the rows and
  // columns of a frame the oldest node lacks are zero. The open slots, in order, are the blocks
  // its residual spans.
  int open_slots(int* slots) const;
  double* slot_params(int slot);
  void add_prior_residual(ceres::Problem& problem);
  // The factors that belong to node `id` and its frames: pose, opening and walk factors, and
  // the deck contact.
  void add_node_residuals(ceres::Problem& problem, NodeId id);

  FusionConfig config_;
  std::vector<Node> nodes_;
  std::size_t count_ = 0;
  NodeId oldest_ = 0;
  std::vector<Factor> factors_;
  // The linearised prior: ½δᵀHδ + gᵀδ with δ the tangent at the slots' linearisation points.
  double prior_points_[kPoseParams * kMaxPriorBlocks] = {};
  PriorSlots prior_H_ = PriorSlots::Zero();
  PriorSlotVector prior_g_ = PriorSlotVector::Zero();
  Matrix6d latest_covariance_ = Matrix6d::Identity();
  PoseManifold manifold_;
  double deck_height_m_ = 0;  // the first node's height: the deck contact factors' reference
};

}  // namespace deckloc::est::fusion
