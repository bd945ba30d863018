#pragma once
// Every tunable of the hand-eye calibration (paper §2.1, eq. 1, AX = XB), with its default.
#include <opencv2/calib3d.hpp>

namespace deckloc::est::calib {

// How relative motions are cut from the two odometries (stamped_pose_interpolation.hpp).
struct MotionPairingConfig {
  // A motion pair spans at least this long: shorter motions are mostly odometry noise.
  double min_span_s = 0.5;
  // Samples of one odometry farther than this from the nearest sample of the other on either side
  // are not interpolated (a gap: one sensor dropped out).
  double max_interpolation_gap_s = 0.25;
};

struct HandEyeConfig {
  int min_pairs = 4;  // fewer motion pairs and the solve is refused
  // OpenCV's linear solver for the initial estimate (cv::calibrateHandEye). Park-Martin: least
  // squares on the rotation logarithms, then on the translations.
  cv::HandEyeCalibrationMethod initial_method = cv::CALIB_HAND_EYE_PARK;
  // Only motions that rotate at least this much go into the linear initial solve: the rotation
  // axis of a near-zero rotation is noise and spoils Tsai/Park. The refinement uses every pair.
  double min_initial_rotation_rad = 0.01;
  // OpenCV's solvers use every pair of stations (O(n^2)): 60 stations cost 18 ms. The chain of
  // motions is sampled down to at most this many stations (every motion still enters through the
  // chained products); 12 stations give 66 station pairs.
  int max_initial_stations = 12;

  // Noise of one relative motion of the odometries, per axis (1 sigma). They whiten the residuals
  // of the refinement and scale the covariance and the observability report.
  double rotation_sigma_rad = 0.002;
  double translation_sigma_m = 0.01;
  // Cauchy loss on each pair's whitened 6-vector residual, in sigmas: a pair whose residual is
  // far beyond this (an odometry failure, a wrong time alignment) gets little weight.
  double robust_loss_scale = 3.0;
  int max_iterations = 50;
  // Refine X's rotation only, its translation held at the prior's (no OpenCV start): for a test
  // of what a few seconds of taxiing observe (recent_pairs_change_test.hpp).
  bool hold_translation = false;

  // A prior on X around the caller's current extrinsic keeps directions the motions do not
  // observe where they were, instead of letting noise set them. Wide: it must not pull an
  // observed direction.
  double prior_rotation_sigma_rad = 0.2;
  double prior_translation_sigma_m = 0.5;

  // Observability: a direction whose standard deviation from the motions alone (prior excluded)
  // exceeds this is reported weak. The accuracy targets: 1 cm, 0.2 degrees.
  double weak_rotation_std_rad = 0.0035;
  double weak_translation_std_m = 0.01;
};

}  // namespace deckloc::est::calib
