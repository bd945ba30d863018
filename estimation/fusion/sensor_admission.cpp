// FusionEstimator's decision, per node interval, on which sensor's motion enters the graph
// (fusion_estimator.hpp): each one's health and the motion model (eq. 17), the chi-square gate
// between them with the gyro as third witness, the window gate, and the re-admission hysteresis.
// The rest of the estimator (measurements in, nodes, factors, outputs) is fusion_estimator.cpp.
#include <algorithm>
#include <cmath>

#include "estimation/fusion/fusion_estimator.hpp"

namespace deckloc::est::fusion {

Eigen::Vector3d FusionEstimator::arbiter_gyro_sigma(double dt) const {
  return Eigen::Vector3d(config_.gyro.deck_rate_error_horizontal_radps, config_.gyro.deck_rate_error_horizontal_radps,
                         config_.gyro.deck_rate_error_vertical_radps) *
         dt;
}

std::optional<FusionEstimator::GyroCheck> FusionEstimator::gyro_check(const Eigen::Matrix3d& R,
                                                                      const Eigen::Matrix3d& rotation_covariance,
                                                                      double t0, double t1) const {
  if (!config_.gyro.enabled) return std::nullopt;
  const std::optional<Eigen::Matrix3d> R_gyro = gyro_.rotation_between(t0, t1);
  if (!R_gyro) return std::nullopt;
  const Eigen::Vector3d gyro_sigma = arbiter_gyro_sigma(t1 - t0);
  // Right perturbation: R = R_gyro Exp(r), as the sensor's rotation covariance is.
  const Eigen::AngleAxisd r(R_gyro->transpose() * R);
  const Eigen::Vector3d v = r.angle() * r.axis();
  const Eigen::Matrix3d cov = rotation_covariance + Eigen::Matrix3d(gyro_sigma.cwiseProduct(gyro_sigma).asDiagonal());
  return GyroCheck{v.dot(cov.ldlt().solve(v)), *R_gyro};
}

std::optional<bool> FusionEstimator::gyro_blames_visual(const Candidate& visual, const Candidate& lidar, double t0,
                                                        double t1, SensorStatus& vs, SensorStatus& ls) const {
  const std::optional<GyroCheck> v = gyro_check(visual.motion.linear(), visual.tested_covariance.bottomRightCorner<3, 3>(), t0, t1);
  const std::optional<GyroCheck> l = gyro_check(lidar.motion.linear(), lidar.tested_covariance.bottomRightCorner<3, 3>(), t0, t1);
  if (!v || !l) return std::nullopt;
  const double threshold = chi_square_quantile(3, config_.disagreement_gate_z);
  vs.gyro_chi2 = v->chi2;
  ls.gyro_chi2 = l->chi2;
  vs.gyro_chi2_threshold = ls.gyro_chi2_threshold = threshold;
  const bool visual_off = vs.gyro_chi2 > threshold, lidar_off = ls.gyro_chi2 > threshold;
  if (visual_off == lidar_off) return std::nullopt;  // both or neither: the gyro does not tell
  return visual_off;
}

void FusionEstimator::decide(Candidate& visual, Candidate& lidar, bool lidar_degenerate, double t0, double t1,
                             FusedPose& out) {
  const double dt = t1 - t0;
  SensorStatus& vs = out.sensors[static_cast<int>(Sensor::kCamera)];
  SensorStatus& ls = out.sensors[static_cast<int>(Sensor::kLidar)];
  const double min_p = config_.motion_model.min_probability;
  bool visual_pass = visual.present && visual.probability >= min_p;
  bool lidar_pass = lidar.present && lidar.probability >= min_p;
  vs.verdict = visual.present ? (visual_pass ? SensorVerdict::kUsed : SensorVerdict::kMotionModel)
                              : (visual_health_ == OdometryHealth::kLost ||
                                         (config_.visual_weak_is_failure && visual_health_ == OdometryHealth::kWeak)
                                     ? SensorVerdict::kOwnHealth
                                     : SensorVerdict::kNoData);
  if (!lidar.present) ls.verdict = SensorVerdict::kNoData;
  else ls.verdict = lidar_pass ? SensorVerdict::kUsed : SensorVerdict::kMotionModel;
  if (visual.present && lidar.present) {
    const Disagreement d =
        disagreement_of(visual.motion, visual.tested_covariance, lidar.motion, lidar.tested_covariance,
                        0.1 * config_.degenerate_variance);
    const double threshold = chi_square_quantile(std::max(d.dof, 1), config_.disagreement_gate_z);
    vs.disagreement_chi2 = ls.disagreement_chi2 = d.chi2;
    vs.chi2_threshold = ls.chi2_threshold = threshold;
    if (d.chi2 <= threshold && (!visual_pass || !lidar_pass)) {
      // One or both leave the motion model, but the two agree: the aircraft's motion changed
      // (two independent sensors saying so outweigh the model); keep both. On the nominal deck
      // at 81.8 s the camera failed the model (p 0.64) against fused motion dragged by a
      // degenerate lidar it agreed with (chi2 9.9 of 20.7); leaving it out left that lidar
      // alone, and the fused heading went 3.4 degrees off.
      visual_pass = lidar_pass = true;
      vs.verdict = ls.verdict = SensorVerdict::kUsed;
    } else if (d.chi2 > threshold && visual_pass && lidar_pass) {
      // They disagree although both fit the model. When the gyro's rotation over the interval
      // sides with one, the other is left out: at extrinsic_shift's knock of the camera mount
      // (2 degrees in 0.2 s) the camera's small covariance put the blame on the lidar and the
      // knock into the fused pose. Else the one that fits the model clearly worse is left out;
      // when they fit it alike, the one whose own covariance explains the disagreement best
      // (the smaller Mahalanobis distance under its own covariance: the noisier along it).
      const std::optional<bool> gyro_says = gyro_blames_visual(visual, lidar, t0, t1, vs, ls);
      bool blame_visual = visual.probability < lidar.probability;
      if (gyro_says) {
        blame_visual = *gyro_says;
      } else if (std::abs(visual.probability - lidar.probability) <= config_.disagreement_probability_margin) {
        blame_visual = first_likelier_in_error(visual.motion, visual.tested_covariance, lidar.motion,
                                               lidar.tested_covariance);
      }
      const SensorVerdict why = gyro_says ? SensorVerdict::kGyroDisagreement : SensorVerdict::kDisagreement;
      if (blame_visual) {
        visual_pass = false;
        vs.verdict = why;
      } else {
        lidar_pass = false;
        ls.verdict = why;
      }
    }
  }
  // The window holds the intervals both sensors passed so far (whether they were used or not):
  // a sensor left out by it stays out while the disagreement lasts. An interval one of them
  // failed is the other tests' to judge, and a window that held it would blame its effect on
  // whichever sensor is the noisier.
  if (visual_pass && lidar_pass && !lidar_degenerate) {
    window_.add(dt, visual.motion, visual.reported_covariance, lidar.motion, lidar.reported_covariance);
  } else {
    window_.clear();
  }
  if (visual_pass && lidar_pass) {
    // Both pass this interval: the window tests whether their motions still agree summed up.
    const WindowDisagreement w = window_.test();
    vs.window_chi2 = ls.window_chi2 = w.chi2;
    vs.window_chi2_threshold = ls.window_chi2_threshold = w.threshold;
    if (w.failed()) {
      (w.visual_likelier ? visual_pass : lidar_pass) = false;
      (w.visual_likelier ? vs : ls).verdict = SensorVerdict::kWindowDisagreement;
    }
  }
  bool visual_in = gates_[0].update(visual_pass);
  bool lidar_in = gates_[1].update(lidar_pass);
  if (visual_pass && !visual_in) vs.verdict = SensorVerdict::kRecovering;
  if (lidar_pass && !lidar_in) ls.verdict = SensorVerdict::kRecovering;
  if (!visual_in && !lidar_in) {
    // Nothing would remain, and coasting on the motion model is worse than any sensor that
    // passes: the hysteresis guards against a sensor that disagrees with another in use, and
    // here there is none. A sensor that passes is admitted at once.
    if (visual_pass) visual_in = gates_[0].admit();
    if (lidar_pass) lidar_in = gates_[1].admit();
    if (visual_in) vs.verdict = SensorVerdict::kUsed;
    if (lidar_in) ls.verdict = SensorVerdict::kUsed;
  }
  if (!visual_in && !lidar_in) {
    // Still nothing: a sensor that failed only the motion model is used for this interval alone
    // (the better fitting of two), its gate staying shut — the model, not the sensor, may be wrong.
    const bool visual_model_only = vs.verdict == SensorVerdict::kMotionModel;
    const bool lidar_model_only = ls.verdict == SensorVerdict::kMotionModel;
    if (visual_model_only && (!lidar_model_only || visual.probability >= lidar.probability)) {
      visual_in = true;
      vs.verdict = SensorVerdict::kUsedAlone;
    } else if (lidar_model_only) {
      lidar_in = true;
      ls.verdict = SensorVerdict::kUsedAlone;
    }
  }
  if (lidar_in && lidar_degenerate) ls.verdict = SensorVerdict::kUsedPartly;
  visual.present = visual_in;
  lidar.present = lidar_in;
  vs.admitted = gates_[0].admitted();
  ls.admitted = gates_[1].admitted();
  vs.motion_probability = visual.probability;
  ls.motion_probability = lidar.probability;
}

}  // namespace deckloc::est::fusion
