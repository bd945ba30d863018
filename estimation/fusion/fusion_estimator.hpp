#pragma once
// The fusion of the visual and the lidar odometry (paper §4, Algorithm 1): a node T_deck_body at
// every lidar scan stamp (or, while no scan arrives, at the scan period from the visual odometry
// alone), between factors from the lidar's scan-to-scan and scan-to-map motions and from the
// visual frame-to-frame motions composed over each node interval, all mapped into the body frame
// through the sensors' mounts, each weighted by its covariance; solved with Ceres over a fixed-lag
// window (sliding_window_graph.hpp).
//
// Before a node interval's factors enter the graph each sensor's motion over it is tested
// (failure_tests.hpp): its odometry's own health (visual lost or weak, lidar lost; a degenerate
// lidar direction is left out alone), the motion model (eq. 17) against the fused motion of the
// interval before, the chi-square disagreement with the other sensor, and the same over the last
// disagreement_window_intervals intervals (window_disagreement_test.hpp: a small bias of every
// interval adds up there); when the two disagree over an interval and the gyro's rotation over it
// sides with one of them (gyro_rotation_buffer.hpp), the other is the one left out; a sensor
// that fails is left out (a camera the gyro blamed has its mount followed: camera_mount_step.hpp) and comes back only after passing for
// readmit_intervals intervals. When either sensor fails the motion model but the two agree with
// each other, the motion changed and both are kept.
// Each sensor enters the graph as its trajectory, a pose per node that walks by its motions and
// ties to the node by its white noise (sliding_window_graph.hpp); after it was left out it starts
// a new one at the fused pose (its re-initialisation).
//
// Measurements may arrive in any order between the two odometries; a node waits (visual_wait_s
// in lidar data time) for the visual frames that cover it. Pure: no threads, clocks or I/O.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "estimation/fusion/camera_mount_step.hpp"
#include "estimation/fusion/failure_tests.hpp"
#include "estimation/fusion/fusion_config.hpp"
#include "estimation/fusion/fusion_types.hpp"
#include "estimation/fusion/gyro_rotation_buffer.hpp"
#include "estimation/fusion/sliding_window_graph.hpp"
#include "estimation/fusion/visual_interval_composer.hpp"
#include "estimation/fusion/window_disagreement_test.hpp"

namespace deckloc::est::fusion {

class FusionEstimator {
 public:
  // `visual_expected` / `lidar_expected`: whether that odometry runs at all (a node does not wait
  // for a sensor that does not exist).
  FusionEstimator(const FusionConfig& config, const Eigen::Isometry3d& initial_pose, bool visual_expected,
                  bool lidar_expected);

  // The mounts that map each sensor's motions into the body frame; the calibration may update
  // the camera's at any time (it applies to measurements added afterwards), which ends any mount
  // step the fusion itself is following.
  void set_extrinsics(const Eigen::Isometry3d& T_body_camera, const Eigen::Isometry3d& T_body_lidar);

  // Starts the fused trajectory afresh at T_deck_body, the pose at the latest node (or at the
  // first node's start, before there is one): the deck handler's parking spot (CAN
  // DL_SetInitialPose), or the latest fused pose on a reset (DL_Reset). The window becomes that
  // one node, with the initial covariance; the sensors' trajectories start again from it and
  // their gates admit them. Nodes waiting for visual frames follow as usual, and poses already
  // solved stay queued for pop_fused(). The last interval's body-frame motion remains the
  // reference of the motion-model test.
  void restart_at(const Eigen::Isometry3d& T_deck_body);
  // Starts afresh after a pause of the service (CAN DL_ModeRequest standby), during which no
  // measurement came: the window and the nodes waiting for visual frames are stale and the motion
  // across the pause is unknown, so they go, with the motion model's reference; the first lidar
  // motion after the pause starts the graph at T_deck_body at its start, as a run's first does at
  // the initial pose. Nothing is interpolated or coasted across the pause.
  void restart_after_pause(const Eigen::Isometry3d& T_deck_body);
  // The stamp of the latest node, when there is one (the time restart_at's pose is taken at).
  std::optional<double> latest_node_stamp_s() const {
    if (graph_.empty()) return std::nullopt;
    return graph_.stamp_of(graph_.latest());
  }
  // The latest fused pose (the restart's pose until a node follows it), or the initial pose
  // before the first node was solved.
  Eigen::Isometry3d latest_pose() const { return counters_.nodes > 0 ? latest_.T_deck_body : initial_pose_; }

  // Takes one measurement and solves every node it completes; their poses queue for pop_fused().
  void add(const OdometryMeasurement& m);
  // Takes one gyro sample (body frame), in time order. Samples should reach the estimator before
  // the odometry measurements of the same time; a node whose interval they do not cover is
  // decided without the gyro.
  void add_gyro(const GyroSample& sample);
  bool pop_fused(FusedPose& out);

  // The latest fused node carried forward by the visual increments since (when the visual
  // odometry is admitted and covers that time): T_deck_body at `stamp_s` with its covariance.
  // Where the gyro's rotation over that time refutes theirs (the arbiter's gate), the node's last
  // motion carried on at its velocity and turned by the gyro instead (coasted set).
  std::optional<FusedPose> predicted() const;

  const SlidingWindowGraph& graph() const { return graph_; }
  const FusionCounters& counters() const { return counters_; }
  const FusionConfig& config() const { return config_; }

 private:
  struct LidarCandidate {
    bool present = false;
    double from_s = 0;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    Matrix6d covariance = Matrix6d::Identity();           // with the degenerate direction inflated
    Matrix6d reported_covariance = Matrix6d::Identity();  // without
    bool degenerate = false;
    Vector6d degenerate_direction = Vector6d::Zero();  // unit, body frame
    bool degenerate_direction_inertial = false;        // see OdometryMeasurement
    OdometryHealth health = OdometryHealth::kOk;
  };
  struct PendingNode {
    double stamp_s = 0;
    LidarCandidate scan, map;
  };
  struct Candidate {
    bool present = false;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    Matrix6d covariance = Matrix6d::Identity();  // as reported, scaled (and degenerate-inflated)
    Matrix6d reported_covariance = Matrix6d::Identity();  // as reported, scaled
    Matrix6d tested_covariance = Matrix6d::Identity();  // plus both ends' white pose noise
    double probability = 1.0;
    bool degenerate = false;
    Vector6d degenerate_direction = Vector6d::Zero();
    bool degenerate_direction_inertial = false;
  };
  // One sensor's trajectory in its own frame, composed from its admitted motions since it was
  // last (re)started: Z at the latest node, and at recent nodes for motions over several.
  struct Trajectory {
    bool open = false;
    bool broken = false;  // an interval without this sensor's motion: restart at its next use
    Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
    std::array<NodeId, 16> history_node{};
    std::array<Eigen::Isometry3d, 16> history_Z{};
    std::size_t history_next = 0;
    void remember(NodeId id) {
      history_node[history_next % history_node.size()] = id;
      history_Z[history_next % history_Z.size()] = Z;
      ++history_next;
    }
    const Eigen::Isometry3d* at(NodeId id) const {
      for (std::size_t i = 0; i < history_node.size() && i < history_next; ++i) {
        if (history_node[i] == id) return &history_Z[i];
      }
      return nullptr;
    }
  };

  void add_visual(const OdometryMeasurement& m);
  void add_lidar(const OdometryMeasurement& m);
  LidarCandidate lidar_candidate_of(const OdometryMeasurement& m) const;
  void process_ready();
  bool next_ready(PendingNode& node);
  void pop_pending(PendingNode& node);  // the oldest pending node, out of the queue
  void finalise(const PendingNode& node);
  void decide(Candidate& visual, Candidate& lidar, bool lidar_degenerate, double t0, double t1, FusedPose& out);
  // A rotation over [t0, t1] with its covariance (right perturbation) against the gyro's: the
  // 3-dof chi-square and the gyro's rotation; nullopt when the arbiter is off or the samples do
  // not cover the span.
  struct GyroCheck {
    double chi2 = 0;
    Eigen::Matrix3d R_gyro = Eigen::Matrix3d::Identity();
  };
  std::optional<GyroCheck> gyro_check(const Eigen::Matrix3d& R, const Eigen::Matrix3d& rotation_covariance, double t0,
                                      double t1) const;
  // Each sensor's rotation over [t0, t1] against the gyro's (3-dof chi-square into the statuses);
  // when exactly one fails, whether it is the camera. nullopt: no gyro, or it decides nothing.
  std::optional<bool> gyro_blames_visual(const Candidate& visual, const Candidate& lidar, double t0, double t1,
                                         SensorStatus& vs, SensorStatus& ls) const;
  void push_output(const FusedPose& pose);
  // Puts sensor s's motion over prev -> id into the graph as a pose of its trajectory.
  void add_trajectory_pose(int s, const Candidate& c, NodeId prev, NodeId id, double dt,
                           const Eigen::Isometry3d* Z_override);
  Matrix6d pose_noise_of(int s) const;
  // The gyro's rotation R over prev -> id (dt long) as a factor between the two nodes; nullopt:
  // its samples did not cover the interval.
  void add_gyro_rotation(NodeId prev, NodeId id, double dt, const std::optional<Eigen::Matrix3d>& R);
  // The arbiter's error of the gyro against the deck over dt, about body x, y, z (1 sigma): the
  // ship's rate, steady over it, times its length.
  Eigen::Vector3d arbiter_gyro_sigma(double dt) const;

  FusionConfig config_;
  Eigen::Isometry3d initial_pose_;
  bool visual_expected_, lidar_expected_;
  Eigen::Isometry3d T_body_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_lidar_ = Eigen::Isometry3d::Identity();
  SlidingWindowGraph graph_;
  VisualIntervalComposer visual_;
  std::array<SensorGate, kSensorCount> gates_;
  WindowDisagreementTest window_;
  GyroRotationBuffer gyro_;
  CameraMountStepTracker mount_step_;
  std::array<Trajectory, kSensorCount> trajectories_{};

  std::array<PendingNode, 8> pending_{};  // nodes from the lidar waiting for the visual frames
  std::size_t pending_head_ = 0, pending_count_ = 0;
  std::array<FusedPose, 16> outputs_{};
  std::size_t output_head_ = 0, output_count_ = 0;

  double visual_latest_s_ = -1e300, lidar_latest_s_ = -1e300;
  OdometryHealth visual_health_ = OdometryHealth::kOk;
  bool have_motion_model_ = false;
  Eigen::Isometry3d last_interval_motion_ = Eigen::Isometry3d::Identity();
  double last_interval_s_ = 0;
  FusedPose latest_;
  FusionCounters counters_;
};

}  // namespace deckloc::est::fusion
