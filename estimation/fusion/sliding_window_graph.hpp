#pragma once
// The fixed-lag factor graph: at most `window_nodes` poses T_deck_body at node stamps and, at
// each node, one sensor pose P_s,j per sensor whose trajectory passes through it — the body as
// that odometry's trajectory places it. Factors:
//   - pose factors P_s,j ≈ T_j (the odometry's white noise around its trajectory),
//   - walk factors P_s,j-1·M_s,j ≈ P_s,j with M the odometry's motion over the interval and the
//     covariance of its drift over it,
//   - between factors among nodes (coasting on the motion model, a degenerate lidar's motion),
//   - deck contact factors (deck_contact_factor.hpp) when on,
//   - one linearised prior over the oldest node and its sensor poses.
//
// Why poses and not only increments: both odometries register against a local map (the lidar's
// scan-to-map, the camera's local map points), so their error is mostly white around a slowly
// drifting trajectory — an interval's motion error is the difference of two pose errors, and
// consecutive intervals' errors are anti-correlated. Between factors alone treat them as
// independent: whenever a gate leaves one sensor out for one interval and the other for the next,
// the errors stop cancelling and the fused path walks away (the nominal deck, 20 s: fused 0.070 m
// against the camera's 0.019 m and the lidar's 0.043 m). The sensor pose is T_deck_odometry·Z_j
// (its frame times its trajectory) written as one pose at the body:
//   - a frame per node, not one rigid frame per window: within the window's 1 s the odometries
//     drift by more than their white noise (nominal's whole run, 0.29 m ATE with a rigid frame);
//   - at the body, not at the odometry's origin: a frame perturbed about an origin 180 m behind
//     the aircraft is nearly singular between rotation and translation and its linearisation
//     fails within a degree — on nominal's last second the solver stopped converging and the
//     whole window turned 1 degree and slid 0.9 m between two solves.
//
// When a node is added to a full window the oldest node is marginalised properly: the prior and
// every factor on the oldest node or its sensor poses are linearised at the current estimate and
// those are eliminated (Schur complement), which leaves a joint prior over the next node and its
// sensor poses — so what the window forgets still ties the sensors' trajectories to the past.
// Storage is allocated at construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace ceres {
class Problem;
}

#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/linearised_prior_factor.hpp"
#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

using NodeId = std::int64_t;
inline constexpr int kSensorPosesPerNode = 2;  // one per sensor (fusion_types.hpp Sensor)

struct GraphSolveSummary {
  int iterations = 0;
  bool converged = false;
  bool covariance_ok = false;
  double final_cost = 0;
};

class SlidingWindowGraph {
 public:
  // Between factors per node the storage is sized for: coasting, a degenerate lidar's motion, a
  // lidar motion over several intervals, the gyro's rotation, and one spare.
  static constexpr int kFactorsPerNode = 5;

  explicit SlidingWindowGraph(const FusionConfig& config);

  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  std::size_t capacity() const { return nodes_.size(); }
  // Between factors, and the pose and walk factors of the sensor poses (two each).
  std::size_t factor_count() const;
  std::size_t factor_capacity() const { return factors_.capacity() + 2 * kSensorPosesPerNode * nodes_.size(); }

  // The first node, with the prior that fixes the gauge. Ends every trajectory.
  NodeId start(double stamp_s, const Eigen::Isometry3d& pose, const Matrix6d& covariance);
  // No node until the next start().
  void clear() {
    count_ = 0;
    oldest_ = 0;
    factors_.clear();
  }
  // A new latest node (later than the latest), initialised at `guess`; marginalises the oldest
  // node first when the window is full.
  NodeId add_node(double stamp_s, const Eigen::Isometry3d& guess);
  // The node whose stamp is within `tolerance_s` of `stamp_s`, or -1.
  NodeId node_at(double stamp_s, double tolerance_s) const;
  // A between factor T_from_to with its covariance; false when a node has left the window or the
  // factor storage is full (the caller reports it).
  bool add_between(NodeId from, NodeId to, const Eigen::Isometry3d& measured, const Matrix6d& covariance);

  // Sensor `s` starts a new trajectory at node `at`: its pose there starts at `guess` with a
  // prior of `covariance` (right perturbation, body frame), walking from no pose before. A pose
  // `s` already has at `at` is replaced (what the prior knew of it is dropped). False when the
  // node has left the window.
  bool open_trajectory(int s, NodeId at, const Eigen::Isometry3d& guess, const Matrix6d& covariance);
  // Sensor `s`'s trajectory pose Z = T_odometry_body at `node`, with the covariance of its white
  // noise (body frame). At the node its trajectory was opened at, that pose takes it; at a later
  // node the trajectory must have a pose at the node before, and the new pose walks from that one
  // by the motion between their Z with `walk_covariance` (the odometry's drift over the interval,
  // body frame at `node`). False when that pose is missing or the node has left the window.
  bool add_pose(int s, NodeId node, const Eigen::Isometry3d& Z, const Matrix6d& covariance,
                const Matrix6d& walk_covariance);
  bool has_sensor_pose(int s, NodeId id) const { return contains(id) && node(id).sensor_poses[static_cast<std::size_t>(s)].present; }

  GraphSolveSummary solve();

  NodeId oldest() const { return oldest_; }
  NodeId latest() const { return oldest_ + static_cast<NodeId>(count_) - 1; }
  bool contains(NodeId id) const { return count_ > 0 && id >= oldest_ && id <= latest(); }
  double stamp_of(NodeId id) const { return node(id).stamp_s; }
  Eigen::Isometry3d pose_of(NodeId id) const { return params_to_pose(node(id).params); }
  // The latest node's covariance from the last solve (right perturbation, body frame).
  const Matrix6d& latest_covariance() const { return latest_covariance_; }

 private:
  // Sensor s's pose at a node, with the factors that belong to it.
  struct SensorPose {
    bool present = false;
    bool has_pose = false;
    bool linked = false;       // a walk factor from the previous node's pose (not once that is marginalised)
    bool has_opening = false;  // the prior it was opened with
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
    Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();  // Z at the node before ⁻¹ · Z
    Matrix6d pose_sqrt_information = Matrix6d::Identity();
    Matrix6d walk_sqrt_information = Matrix6d::Identity();
    Eigen::Isometry3d opening = Eigen::Isometry3d::Identity();
    Matrix6d opening_sqrt_information = Matrix6d::Identity();
  };
  struct Node {
    double stamp_s = 0;
    double params[kPoseParams] = {0, 0, 0, 0, 0, 0, 1};
    std::array<SensorPose, kSensorPosesPerNode> sensor_poses{};
  };
  struct Factor {
    NodeId from = 0, to = 0;
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
    Matrix6d sqrt_information = Matrix6d::Identity();
  };

  Node& node(NodeId id) { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id) % nodes_.size()]; }
  void marginalise_oldest();
  // The prior has fixed slots: 0 the oldest node, 1 + s sensor s's pose at it; the rows and
  // columns of a pose the oldest node lacks are zero. The open slots, in order, are the blocks
  // its residual spans.
  int open_slots(int* slots) const;
  double* slot_params(int slot);
  void add_prior_residual(ceres::Problem& problem);
  // The factors that belong to node `id` and its sensor poses: pose, opening and walk factors, and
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
