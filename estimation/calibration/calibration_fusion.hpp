#pragma once
// Fusion of the hand-eye and the mutual-information estimates of T_camera_lidar (paper §2.3).
//
// Baseline, eqs. 8-9: f = alpha L_hand-eye + (1 - alpha) L_MI with alpha = 0.5 when the image has
// more than delta features, else 0 (few features: the visual odometry behind the hand-eye
// estimate is not trusted). The paper does not say how two poses are averaged; here the blend is
// along the geodesic from the MI estimate to the hand-eye one, in perturbed_extrinsic()'s
// parametrisation.
//
// Per-degree-of-freedom fusion: the same blend, but each direction weighted by how well each
// method determines it - the information-weighted mean of the two estimates (their inverse
// covariances), linearised at the MI estimate. Planar taxiing leaves hand-eye's translation along
// the yaw axis unobserved (huge variance there), so that direction comes from MI, while the
// directions hand-eye observes over many motions outweigh a single frame's MI.
#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/hand_eye_calibration.hpp"
#include "estimation/calibration/mutual_information_calibration.hpp"

namespace deckloc::est::calib {

struct PaperFusionConfig {
  int feature_threshold = 100;  // delta of eq. 9: image features above which alpha = 0.5
  double alpha_with_features = 0.5;
};

// The two methods' results as fusion inputs; not valid when the method gave no estimate. The MI
// covariance comes from mutual_information_covariance() (its caller has the frames).
ExtrinsicEstimate estimate_of(const HandEyeResult& hand_eye);
ExtrinsicEstimate estimate_of(const MutualInformationResult& mutual_information, const Matrix6& covariance);

// eq. 9.
double paper_alpha(int image_features, const PaperFusionConfig& config = {});

// eq. 8 with alpha given; both estimates must be valid (otherwise the valid one is returned).
ExtrinsicEstimate fuse_paper(const ExtrinsicEstimate& hand_eye, const ExtrinsicEstimate& mutual_information,
                             double alpha);

// Information-weighted, per degree of freedom; covariance (I_he + I_mi)^-1. An invalid input is
// left out.
ExtrinsicEstimate fuse_by_information(const ExtrinsicEstimate& hand_eye, const ExtrinsicEstimate& mutual_information);

}  // namespace deckloc::est::calib
