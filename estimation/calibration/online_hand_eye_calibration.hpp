#pragma once
// The online (in-run) hand-eye calibration of X = T_camera_lidar (paper §2.1, eq. 1, AX = XB):
// relative motions of the two odometries arrive one by one; they are chained into a pose history
// per sensor (each in its own odometry world), the camera's poses are interpolated to the lidar's
// stamps (stamped_pose_interpolation.hpp), the motion pairs cut from them go into a sliding window
// of fixed capacity (motion_pair_window.hpp), and each solve over the window (hand-eye + robust
// refinement, hand_eye_calibration.hpp) feeds the tracker (extrinsic_tracker.hpp: gate, change
// detection, status).
//
// Every buffer is allocated at construction with capacities from the config: nothing grows with the
// length of the run. The caller decides when to call solve() (the service: at its configured rate).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "estimation/calibration/extrinsic_tracker.hpp"
#include "estimation/calibration/hand_eye_calibration.hpp"
#include "estimation/calibration/motion_pair_window.hpp"
#include "estimation/calibration/mount_step_detector.hpp"
#include "estimation/calibration/recent_pairs_change_test.hpp"
#include "estimation/calibration/stamped_pose_interpolation.hpp"
#include "estimation/calibration/unobserved_direction_hold.hpp"

namespace deckloc::est::calib {

struct OnlineHandEyeConfig {
  MotionPairingConfig pairing;
  HandEyeConfig hand_eye;
  ExtrinsicTrackerConfig tracker;
  // Each solve tests its newest pairs alone against the rest of the window; out of the gate in
  // tracker.change_confirmations consecutive solves, the mount moved within them: the window is cut
  // to them and the tracker restarts from a solve over them.
  RecentPairsChangeConfig recent_change;
  // A knock seen in one pair's rotation (mount_step_detector.hpp): the tracker restarts at the
  // stepped mount, with this 1 sigma, and the window keeps only the pairs after it.
  MountStepConfig mount_step;
  double mount_step_translation_sigma_m = 0.03;
  double mount_step_rotation_sigma_rad = 0.0035;
  // Motion pairs the hand-eye solve runs over: the most recent ones. 60 pairs of 0.5 s span the
  // last 30 s of motion; a mount shift has left the window after that.
  std::size_t window_pairs = 60;
  // New pairs since the previous solve before the next one is worth running.
  std::size_t min_new_pairs = 2;
  // Successive solves share most of their pairs. true: each solve's covariance is scaled by
  // window / new pairs before the tracker takes it, so every pair counts once on average (an
  // honest tracker covariance; the estimate moves more slowly: a synthetic start 5 cm / 2 degrees
  // off needs ~60 s to come within 3 cm / 0.1 degree). false: the tracker follows the window's
  // solve within a few updates, its covariance optimistic by up to that factor - on the simulated
  // nominal deck this made the tracker take a swing of the hand-eye solve for a mount change
  // (a false change at 14 s, then 29 cm off along the poorly observed axes).
  bool overlap_scaling = true;
  // Directions the window's motions do not observe get no information in the tracker's update
  // (unobserved_direction_hold.hpp): the tracker keeps its value there.
  UnobservedHoldConfig unobserved_hold;
  // Poses kept per sensor while waiting to be cut into pairs (a camera outage leaves the lidar's
  // piling up: the oldest are dropped and counted). 256 poses hold 8 s of camera frames at 30 Hz.
  std::size_t history_capacity = 256;
  // Two motions chain when the second starts within this of the first's end; otherwise the chain
  // restarts (a new odometry world: no pair spans the break).
  double chain_tolerance_s = 0.001;
  // 1 sigma of the initial (configured) extrinsic the tracker starts from.
  double initial_translation_sigma_m = 0.05;
  double initial_rotation_sigma_rad = 0.035;
};

// One solve's outcome: what hand-eye gave over the window and what the tracker made of it.
struct OnlineHandEyeUpdate {
  HandEyeResult hand_eye;
  ExtrinsicEstimate measurement;  // as offered to the tracker (covariance scaled for the overlap)
  HeldDirections held;            // directions the measurement gave no information along
  ExtrinsicState state;
  RecentPairsChangeResult recent;  // the newest pairs' change test
  bool recent_change = false;      // this solve confirmed a change from the newest pairs
  std::optional<MountStep> mount_step;  // this update restarted the tracker at a knock
  std::size_t pairs = 0;       // in the window
  std::size_t new_pairs = 0;   // since the previous solve
  std::int64_t newest_pair_ns = 0;  // end of the newest pair in the window
};

struct OnlineHandEyeCounters {
  std::uint64_t camera_motions = 0, lidar_motions = 0;
  std::uint64_t chain_breaks = 0;       // motions that did not continue their sensor's chain
  std::uint64_t history_dropped = 0;    // poses dropped because a history was full
  std::uint64_t pairs_cut = 0;
  std::uint64_t solves = 0, failed_solves = 0;
  std::uint64_t mount_steps = 0;  // knocks taken (mount_step_detector.hpp)
};

class OnlineHandEyeCalibration {
 public:
  OnlineHandEyeCalibration(const Isometry3& initial_T_camera_lidar, const OnlineHandEyeConfig& config = {});

  // A relative motion T_from_to of one odometry, in its sensor frame. `usable` false (tracking
  // lost, degenerate): it is not a measurement; the chain restarts after it.
  void add_camera_motion(std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T_from_to, bool usable);
  void add_lidar_motion(std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T_from_to, bool usable);

  // Cuts the pairs the histories now allow and, when enough are new, solves over the window and
  // updates the tracker. nullopt when no solve ran.
  std::optional<OnlineHandEyeUpdate> solve();
  // Starts again from the initial extrinsic and its prior (a commanded reset): both sensors'
  // pose histories, the pair window and the tracked estimate are dropped; the counters go on.
  void restart();

  const ExtrinsicState& state() const { return tracker_.state(); }
  const OnlineHandEyeCounters& counters() const { return counters_; }
  std::size_t window_size() const { return window_.size(); }

 private:
  struct Chain {
    std::vector<StampedPose> history;
    std::int64_t last_ns = 0;
    bool started = false;
  };
  void add_motion(Chain& chain, std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T, bool usable);
  void append(Chain& chain, const StampedPose& pose);
  void cut_pairs();
  OnlineHandEyeUpdate take_mount_step();
  OnlineHandEyeUpdate begin_update();
  void remember_new_pairs(std::size_t n);
  std::size_t recent_new_pairs(std::size_t solves) const;

  OnlineHandEyeConfig config_;
  Chain camera_, lidar_;
  MotionPairWindow window_;
  std::vector<MotionPair> window_pairs_;  // scratch for the solve, reserved to the window's capacity
  std::vector<MotionPair> recent_pairs_;  // scratch for the recent-pairs test, reserved likewise
  int recent_out_of_gate_run_ = 0;
  ExtrinsicTracker tracker_;
  MountStepDetector step_detector_;
  std::optional<MountStep> pending_step_;  // confirmed in cut_pairs(), taken by the next solve()
  ExtrinsicTracker initial_tracker_;     // tracker_ as constructed, for restart()
  std::size_t new_pairs_ = 0;
  std::int64_t newest_pair_ns_ = 0;
  // New pairs of the last solves (a ring), to cut the window back to them after a mount change.
  std::array<std::size_t, 16> recent_new_pairs_{};
  std::size_t recent_next_ = 0, new_pairs_of_current_ = 0;
  OnlineHandEyeCounters counters_;
};

}  // namespace deckloc::est::calib
