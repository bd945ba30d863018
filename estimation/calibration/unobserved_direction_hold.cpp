#include "estimation/calibration/unobserved_direction_hold.hpp"

namespace deckloc::est::calib {
namespace {

// Variance (m^2 or rad^2) that stands for "no information": a 1 km / 1000 rad sigma, so that
// against any tracker covariance (centimetres, degrees) the gain along it is below 1e-9.
constexpr double kNoInformationVariance = 1e6;

}  // namespace

ExtrinsicEstimate hold_unobserved_directions(const ExtrinsicEstimate& measurement,
                                             const HandEyeObservability& observability,
                                             const UnobservedHoldConfig& config,
                                             HeldDirections* held) {
  ExtrinsicEstimate out = measurement;
  HeldDirections count;
  // [dt, dw]: translation in rows 0-2, rotation in 3-5, both in the camera frame, as the
  // observability's axis_camera.
  const auto hold = [&out](int offset, const Eigen::Vector3d& axis) {
    Vector6 v = Vector6::Zero();
    v.segment<3>(offset) = axis.normalized();
    out.covariance += kNoInformationVariance * v * v.transpose();
  };
  if (config.translation_std_m > 0) {
    for (const ObservedDirection& d : observability.translation) {
      if (d.std_dev > config.translation_std_m) {
        hold(0, d.axis_camera);
        ++count.translation;
      }
    }
  }
  if (config.rotation_std_rad > 0) {
    for (const ObservedDirection& d : observability.rotation) {
      if (d.std_dev > config.rotation_std_rad) {
        hold(3, d.axis_camera);
        ++count.rotation;
      }
    }
  }
  if (held != nullptr) *held = count;
  return out;
}

}  // namespace deckloc::est::calib
