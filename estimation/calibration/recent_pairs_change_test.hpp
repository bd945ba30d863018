#pragma once
// Has the mount moved within the last few seconds? A likelihood-ratio test of the newest motion
// pairs against the rest of the window (issue 6: follow a mount shift within 10 s).
//
// The tracker compares each window solve with its estimate; but a window of 60 pairs (30 s) moves
// only as new pairs replace old ones (and its robust loss down-weights the first pairs after a
// shift as outliers), so a shift was confirmed ~17 s after it happened. Here the newest n pairs
// are fitted on their own (X's rotation only, from the window's solution: a few seconds of taxiing
// barely observe its translation) and the drop of their robust cost, C(X_window) - C(X_recent), is
// compared with its distribution when they agree with the window: about chi-square with 3 degrees
// of freedom in units of the residuals' variance, which the window's fit gives (its cost per
// residual at its solution; 1 when the odometries' noise is as configured). Directions the recent
// pairs do not observe barely lower the cost, so the test looks only at what they do observe - for
// straight taxiing, the direction of travel: a 2 degree knock turns a 1 m pair's translation by
// 3.5 cm. Against the window rather than the tracked estimate: after a restart the tracked
// estimate is still rough, and recent pairs that fit better than it are not a new change.
#include <cstddef>
#include <vector>

#include "estimation/calibration/hand_eye_calibration.hpp"

namespace deckloc::est::calib {

struct RecentPairsChangeConfig {
  std::size_t pairs = 8;      // the newest pairs tested (8 x 0.5 s: the last 4 s of motion); 0 = off
  double gate_chi2 = 16.27;   // on the normalised cost drop: 3 dof, 99.9 %
};

struct RecentPairsChangeResult {
  bool tested = false;        // false: too few pairs beyond the recent ones, or the fit failed
  double statistic = 0.0;     // (C(X_window) - C(X_recent)) / residual variance
  bool out_of_gate = false;   // statistic > gate_chi2
  HandEyeResult recent_fit;   // X_recent, from the newest pairs alone (the window's translation)
};

// `pairs`: the window, oldest first; `window_fit`: the window's solve (for the residual variance);
// `scratch` holds the recent pairs (its storage is reused). Tested only when the window holds at
// least twice the recent pairs, so the variance does not come from the recent pairs themselves.
RecentPairsChangeResult test_recent_pairs(const std::vector<MotionPair>& pairs, const HandEyeResult& window_fit,
                                          const HandEyeConfig& hand_eye,
                                          const RecentPairsChangeConfig& config, std::vector<MotionPair>& scratch);

}  // namespace deckloc::est::calib
