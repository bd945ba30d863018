#include "estimation/visual_odometry/tracking_health.hpp"

namespace deckloc::est::vo {

std::string_view to_string(TrackingHealth health) {
  switch (health) {
    case TrackingHealth::kOk: return "ok";
    case TrackingHealth::kWeak: return "weak";
    case TrackingHealth::kLost: return "lost";
  }
  return "?";
}

std::string_view to_string(TrackingReason reason) {
  switch (reason) {
    case TrackingReason::kNone: return "none";
    case TrackingReason::kInitialised: return "initialised";
    case TrackingReason::kFrozenFrame: return "frozen frame";
    case TrackingReason::kLowTexture: return "low texture";
    case TrackingReason::kFewInliers: return "few inliers";
    case TrackingReason::kHighResidual: return "high residual";
    case TrackingReason::kBadInput: return "bad input";
  }
  return "?";
}

}  // namespace deckloc::est::vo
