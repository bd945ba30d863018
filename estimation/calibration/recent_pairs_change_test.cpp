#include "estimation/calibration/recent_pairs_change_test.hpp"

#include <algorithm>

namespace deckloc::est::calib {
namespace {
constexpr double kResidualsPerPair = 6.0;  // rotation and translation parts of AX = XB
}  // namespace

RecentPairsChangeResult test_recent_pairs(const std::vector<MotionPair>& pairs, const HandEyeResult& window_fit,
                                          const HandEyeConfig& hand_eye,
                                          const RecentPairsChangeConfig& config, std::vector<MotionPair>& scratch) {
  RecentPairsChangeResult r;
  if (config.pairs == 0 || !window_fit.ok() || pairs.size() < 2 * config.pairs) return r;
  const auto recent_begin = pairs.end() - static_cast<std::ptrdiff_t>(config.pairs);
  // The residual variance from the window's fit, in the whitened units (1 = the configured noise).
  const double variance = std::max(
      hand_eye_cost(pairs.begin(), pairs.end(), window_fit.T_camera_lidar, hand_eye) /
          (kResidualsPerPair * static_cast<double>(pairs.size())),
      1e-12);
  scratch.assign(recent_begin, pairs.end());
  const Isometry3& X_window = window_fit.T_camera_lidar;
  // The rotation only: a few seconds of taxiing barely observe X's translation, whose freedom would
  // add three noise degrees of freedom to the statistic and no signal.
  HandEyeConfig rotation_only = hand_eye;
  rotation_only.hold_translation = true;
  r.recent_fit = calibrate_hand_eye(scratch, X_window, rotation_only);
  if (!r.recent_fit.ok()) return r;
  const double drop = hand_eye_cost(recent_begin, pairs.end(), X_window, hand_eye) -
                      hand_eye_cost(recent_begin, pairs.end(), r.recent_fit.T_camera_lidar, hand_eye);
  r.tested = true;
  r.statistic = drop / variance;
  r.out_of_gate = r.statistic > config.gate_chi2;
  return r;
}

}  // namespace deckloc::est::calib
