#pragma once
// The time-optimal speed along a route with a piecewise-constant speed limit and a symmetric
// acceleration limit, starting and ending at rest: accelerate at +a_max, cruise at the limit,
// brake at -a_max in time for the next lower limit. The result is a list of phases of constant
// acceleration (+a_max, 0 or -a_max), so distance is exactly quadratic in time inside each phase.
#include <vector>

namespace deckloc::sim::motion {

struct SpeedLimitInterval {
  double length_m = 0.0;      // > 0
  double speed_limit_mps = 0.0;  // > 0
};

struct SpeedPhase {
  double start_time_s = 0.0;
  double duration_s = 0.0;
  double start_distance_m = 0.0;
  double start_speed_mps = 0.0;
  double acceleration_mps2 = 0.0;
};

struct AlongTrackMotion {
  double distance_m = 0.0;
  double speed_mps = 0.0;
  double acceleration_mps2 = 0.0;
};

class SpeedProfile {
 public:
  // Throws std::invalid_argument for an empty route, a non-positive interval length or limit, or
  // a max_acceleration that is not > 0.
  SpeedProfile(const std::vector<SpeedLimitInterval>& intervals, double max_acceleration_mps2);

  // At rest at distance 0 before t = 0 and at the end after duration_s().
  AlongTrackMotion at(double t_s) const;
  // The first time the route reaches `distance_m` (clamped to [0, duration]).
  double time_at_distance(double distance_m) const;

  double duration_s() const { return duration_s_; }
  double length_m() const { return length_m_; }
  const std::vector<SpeedPhase>& phases() const { return phases_; }

 private:
  std::vector<SpeedPhase> phases_;
  double duration_s_ = 0.0;
  double length_m_ = 0.0;
};

}  // namespace deckloc::sim::motion
