#pragma once
// A knock on the camera's mount, seen in one motion pair (issue 6: follow a mount shift within
// 10 s). Hand-eye over a window of taxiing barely sees a 2 degree knock: for a pair's small
// rotation R_B, the rotation residual of a tilted X is about angle(R_B) times the tilt, far under
// the odometries' noise, and the window's change tests rose to a third of their gate on
// `extrinsic_shift`. The knock itself is plain: over the pair that spans it the camera turns by
// the step and the lidar does not. Under the current X the rotation residual
//   r = angle(R_A^-1 R_X R_B R_X^-1)
// of 0.5 s spans of the simulated `nominal`'s vo.tum against its lo.tum is 0.06 degrees median and
// 0.19 at the 99th percentile at half size (0.36, at most 0.57, over the whole run at full size);
// the calibration chains those map-refined lidar motions too (the scan-to-scan ones it chained
// before reached 1.1 degrees at full size, below); over the knock r is the knock, 2 degrees.
//
// A pair out of the gate starts a candidate. Its step is measured over that pair and the next
// (a knock's ramp may straddle two pairs): with T_c0_l0 = X0 and T_c1_l1 = X1 across the span,
// A X1 = X0 B, so X1 = A^-1 X0 B. It is confirmed when the span from the candidate's start, grown
// by each of the next `confirm_pairs` pairs, still disagrees with X0 by more than the gate and
// agrees with X1: a camera frame that was wrong and came back (a glitch) leaves the longer spans
// in agreement with X0, an odometry whose rotation goes on straying in agreement with neither. An
// odometry's rotation that jumps once and stays would pass for a knock: only a third witness (the
// gyro, as fusion has) could tell them apart. X1's rotation is as good as one span's rotations
// (~0.1 degree); its translation carries both odometries' translation errors over the span
// (centimetres), which hand-eye on planar motion cannot refine. A step too large for a mount to
// survive is refused (the odometries failed), and after a step no candidate starts until the
// restarted estimate has had pairs to settle on.
#include <cstdint>
#include <optional>

#include "estimation/calibration/motion_pair.hpp"

namespace deckloc::est::calib {

struct MountStepConfig {
  // Rotation residual of one pair (rad) above which it starts a candidate step; 0 = off. 1 degree:
  // half the knock of `extrinsic_shift`; the simulated odometries' pairs pass it only where one of
  // them strays (below), which the confirmation refuses.
  double gate_rad = 0.0175;
  // Pairs after the step's span over which the step must persist before it is taken: the span
  // grown by each must disagree with the old mount by more than the gate and give the same step
  // within fit_tolerance_rad. A knock stays put (`extrinsic_shift` at half size: 1.82 degrees over
  // the knock's pair, 1.89 and 1.91 over the grown spans); an odometry that strays does not: on
  // `nominal` at full size the lidar odometry's scan-to-scan motions (which the live calibration
  // chained then) turned 1.1 degrees in the half second from 26.5 s, where the truth and the
  // map-refined pose turn 0.2, and their disagreement went on to 1.9 and 2.6 degrees over the next
  // 1.5 s, which this test refused.
  int confirm_pairs = 2;
  double fit_tolerance_rad = 0.0087;  // 0.5 degrees
  // A step larger than this is no knock the mount survives but the odometries failing: refused.
  // The translation is the camera's position in the lidar frame (the mount's, not X's, which a
  // rotation of the camera moves by its lever to the lidar).
  double max_rotation_rad = 0.175;  // 10 degrees
  double max_translation_m = 0.2;
  // After a step, the pairs that must come before the next candidate: the estimate restarted at
  // the step is rough, and its first pairs' residuals are its own error, not a second knock.
  int pairs_between_steps = 20;
};

struct MountStep {
  Isometry3 T_camera_lidar = Isometry3::Identity();  // X1, the mount after the step
  std::int64_t t0_ns = 0, t1_ns = 0;                 // the span the step was measured over
  double residual_rad = 0;                           // of the candidate pair under X0
  std::size_t pairs_after = 0;                       // pairs after the span (in the window)
};

// Rotation residual of a pair under X: angle(R_A^-1 R_X R_B R_X^-1).
double pair_rotation_residual(const MotionPair& pair, const Isometry3& T_camera_lidar);

class MountStepDetector {
 public:
  explicit MountStepDetector(const MountStepConfig& config = {}) : config_(config) {}

  // The next pair in time order with the extrinsic currently tracked. Returns the step once it is
  // confirmed; a gap between pairs drops a candidate.
  std::optional<MountStep> add(const MotionPair& pair, const Isometry3& T_camera_lidar);
  void reset() {
    candidate_ = false;
    pairs_since_step_ = -1;
  }
  bool has_candidate() const { return candidate_; }

 private:
  // X1 over the span from the candidate's start: A X1 = X0 B.
  Isometry3 stepped_mount() const { return A_.inverse() * X0_ * B_; }
  bool survivable(const Isometry3& X0, const Isometry3& X1) const;

  MountStepConfig config_;
  bool candidate_ = false;
  int pairs_in_span_ = 0, pairs_after_ = 0;
  int pairs_since_step_ = -1;  // -1: no step taken yet
  Isometry3 X0_ = Isometry3::Identity(), X1_ = Isometry3::Identity();
  // The camera's and the lidar's motions composed from the candidate's start.
  Isometry3 A_ = Isometry3::Identity(), B_ = Isometry3::Identity();
  std::int64_t t0_ns_ = 0, t_end_ns_ = 0, span_end_ns_ = 0;
  double residual_ = 0;
};

}  // namespace deckloc::est::calib
