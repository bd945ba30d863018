#include "estimation/calibration/calibration_fusion.hpp"

namespace deckloc::est::calib {

ExtrinsicEstimate estimate_of(const HandEyeResult& hand_eye) {
  return {hand_eye.T_camera_lidar, hand_eye.covariance, hand_eye.ok()};
}

ExtrinsicEstimate estimate_of(const MutualInformationResult& mutual_information, const Matrix6& covariance) {
  return {mutual_information.T_camera_lidar, covariance, mutual_information.ok()};
}

double paper_alpha(int image_features, const PaperFusionConfig& config) {
  return image_features > config.feature_threshold ? config.alpha_with_features : 0.0;
}

ExtrinsicEstimate fuse_paper(const ExtrinsicEstimate& hand_eye, const ExtrinsicEstimate& mutual_information,
                             double alpha) {
  if (!hand_eye.valid) return mutual_information;
  if (!mutual_information.valid) return hand_eye;
  ExtrinsicEstimate f;
  const Vector6 d = extrinsic_difference(hand_eye.T_camera_lidar, mutual_information.T_camera_lidar);
  f.T_camera_lidar = perturbed_extrinsic(mutual_information.T_camera_lidar, alpha * d);
  // A fixed blend of two independent estimates.
  f.covariance = alpha * alpha * hand_eye.covariance + (1.0 - alpha) * (1.0 - alpha) * mutual_information.covariance;
  f.valid = true;
  return f;
}

ExtrinsicEstimate fuse_by_information(const ExtrinsicEstimate& hand_eye, const ExtrinsicEstimate& mutual_information) {
  if (!hand_eye.valid) return mutual_information;
  if (!mutual_information.valid) return hand_eye;
  // A direction one method does not observe has a huge variance there, so ~0 information: the
  // other method's value is taken along it.
  const Matrix6 I_he = hand_eye.covariance.ldlt().solve(Matrix6::Identity());
  const Matrix6 I_mi = mutual_information.covariance.ldlt().solve(Matrix6::Identity());
  const Matrix6 I = I_he + I_mi;
  const Vector6 d = extrinsic_difference(hand_eye.T_camera_lidar, mutual_information.T_camera_lidar);
  ExtrinsicEstimate f;
  f.covariance = I.ldlt().solve(Matrix6::Identity());
  f.T_camera_lidar = perturbed_extrinsic(mutual_information.T_camera_lidar, f.covariance * (I_he * d));
  f.valid = true;
  return f;
}

}  // namespace deckloc::est::calib
