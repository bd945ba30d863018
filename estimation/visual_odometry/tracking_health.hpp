#pragma once
// Tracking health as the fusion sees it (issue 5): ok, weak (use with care, inflate its
// covariance) or lost (leave its factors out), with the reason.
#include <string_view>

namespace deckloc::est::vo {

enum class TrackingHealth { kOk, kWeak, kLost };

enum class TrackingReason {
  kNone,
  kInitialised,     // first frame, or a new map after a loss or a pose hint
  kFrozenFrame,     // both images identical to the previous pair: the camera stopped delivering
  kLowTexture,      // too few stereo features
  kFewInliers,      // too few pose inliers
  kHighResidual,    // inliers fit badly or most matches were outliers
  kBadInput,        // empty images or unusable intrinsics
};

std::string_view to_string(TrackingHealth health);
std::string_view to_string(TrackingReason reason);

}  // namespace deckloc::est::vo
