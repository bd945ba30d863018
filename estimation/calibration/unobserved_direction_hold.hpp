#pragma once
// Directions of X = T_camera_lidar that the window's motions do not observe are held where the
// tracker has them (issue 6: "a mount shift is followed quickly and noise is not").
//
// Hand-eye over taxiing leaves part of X unobserved (hand_eye_observability.hpp). On the simulated
// deck, over a 60-pair window, the motion-only 1 sigma of the translation is 0.5-4 m per direction
// and that of the rotation about the camera's optical axis (the direction of travel) 6-22 degrees;
// the other two rotations 0.1-0.2 degrees. Along an unobserved direction a solve's value is set by
// its prior and by the odometries' biases, not by the mount, and the tracker, which takes one solve
// a second, followed those biases a little each time: on full-size `nominal` the translation walked
// 3.4 cm from the configured mount (there the truth) by the end of the run and the rotation about
// the optical axis up to 0.3 degrees. Here a direction whose motion-only standard deviation exceeds
// the hold threshold is given no information in the measurement the tracker takes: the tracker
// keeps its value there (the configured mount, or the knocked one) and its covariance, which grows
// only by the tracker's process noise, says how little is known. Measured with it on full-size
// `nominal`: the camera's centre held to 64 s, then 1.8 cm off by the end (weakly observed in the
// final turn while the lidar odometry's sweeps come out short), the rotation within 0.17 degrees.
#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/hand_eye_observability.hpp"

namespace deckloc::est::calib {

struct UnobservedHoldConfig {
  // A direction whose motion-only 1 sigma exceeds these is held; 0 (either) = that part never held.
  double translation_std_m = 0.05;   // the configured mount's 1 sigma
  double rotation_std_rad = 0.0175;  // 1 degree
};

struct HeldDirections {
  int translation = 0, rotation = 0;
};

// `measurement` with no information along the held directions of `observability` (their
// variance raised so far that a tracker's gain along them is nil), and how many were held.
ExtrinsicEstimate hold_unobserved_directions(const ExtrinsicEstimate& measurement,
                                             const HandEyeObservability& observability,
                                             const UnobservedHoldConfig& config,
                                             HeldDirections* held = nullptr);

}  // namespace deckloc::est::calib
