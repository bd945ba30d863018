#include "sim_hal/motion/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace deckloc::sim::motion {

namespace {

// Phases shorter than this carry no motion worth a phase (rounding leftovers of cruise lengths).
constexpr double kNegligibleDuration_s = 1e-12;

void validate(const std::vector<SpeedLimitInterval>& intervals, double max_acceleration_mps2) {
  if (intervals.empty()) throw std::invalid_argument("speed profile: the route is empty");
  if (!(max_acceleration_mps2 > 0.0) || !std::isfinite(max_acceleration_mps2)) {
    std::ostringstream message;
    message << "speed profile: max acceleration must be > 0 and finite, got " << max_acceleration_mps2
            << " m/s^2";
    throw std::invalid_argument(message.str());
  }
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (!(intervals[i].length_m > 0.0) || !(intervals[i].speed_limit_mps > 0.0)) {
      std::ostringstream message;
      message << "speed profile: interval " << i << " needs length and speed limit > 0, got "
              << intervals[i].length_m << " m at " << intervals[i].speed_limit_mps << " m/s";
      throw std::invalid_argument(message.str());
    }
  }
}

// Speeds at the n + 1 interval boundaries. A boundary may not exceed either neighbouring limit;
// the forward pass caps it by what can be reached accelerating from the previous boundary, the
// backward pass by what can still be braked away before the next. Their minimum is reachable
// from both sides, so each interval becomes an accelerate-cruise-brake trapezoid.
std::vector<double> boundary_speeds(const std::vector<SpeedLimitInterval>& intervals, double a) {
  const std::size_t n = intervals.size();
  std::vector<double> forward(n + 1, 0.0), backward(n + 1, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double limit = std::min(intervals[k].speed_limit_mps, intervals[k + 1].speed_limit_mps);
    forward[k + 1] = std::min(limit, std::sqrt(forward[k] * forward[k] + 2.0 * a * intervals[k].length_m));
  }
  for (std::size_t k = n - 1; k >= 1; --k) {
    const double limit = std::min(intervals[k - 1].speed_limit_mps, intervals[k].speed_limit_mps);
    backward[k] = std::min(limit, std::sqrt(backward[k + 1] * backward[k + 1] + 2.0 * a * intervals[k].length_m));
  }
  std::vector<double> speed(n + 1);
  for (std::size_t k = 0; k <= n; ++k) speed[k] = std::min(forward[k], backward[k]);
  return speed;
}

}  // namespace

SpeedProfile::SpeedProfile(const std::vector<SpeedLimitInterval>& intervals, double max_acceleration_mps2) {
  validate(intervals, max_acceleration_mps2);
  const double a = max_acceleration_mps2;
  const std::vector<double> boundary = boundary_speeds(intervals, a);

  double time = 0.0, distance = 0.0;
  auto add_phase = [&](double duration, double start_speed, double acceleration, double length) {
    if (duration > kNegligibleDuration_s) {
      phases_.push_back({time, duration, distance, start_speed, acceleration});
      time += duration;
    }
    distance += length;
  };
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const double entry = boundary[k], exit = boundary[k + 1];
    const double limit = intervals[k].speed_limit_mps, length = intervals[k].length_m;
    // Peak of the trapezoid: the limit, or where the +a and -a parabolas (in v^2 over distance)
    // from entry and exit meet when the interval is too short to reach it.
    const double peak = std::sqrt(std::min(limit * limit, 0.5 * (entry * entry + exit * exit) + a * length));
    const double accel_length = (peak * peak - entry * entry) / (2.0 * a);
    const double brake_length = (peak * peak - exit * exit) / (2.0 * a);
    const double cruise_length = std::max(0.0, length - accel_length - brake_length);
    add_phase((peak - entry) / a, entry, a, accel_length);
    add_phase(cruise_length / peak, peak, 0.0, cruise_length);
    add_phase((peak - exit) / a, peak, -a, brake_length);
  }
  duration_s_ = time;
  length_m_ = distance;
}

AlongTrackMotion SpeedProfile::at(double t_s) const {
  if (t_s <= 0.0) return {0.0, 0.0, 0.0};
  if (t_s >= duration_s_) return {length_m_, 0.0, 0.0};
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t_s,
                             [](double t, const SpeedPhase& p) { return t < p.start_time_s; });
  const SpeedPhase& phase = *std::prev(it);
  const double tau = t_s - phase.start_time_s;
  AlongTrackMotion motion;
  motion.distance_m = std::min(length_m_, phase.start_distance_m + phase.start_speed_mps * tau +
                                              0.5 * phase.acceleration_mps2 * tau * tau);
  motion.speed_mps = std::max(0.0, phase.start_speed_mps + phase.acceleration_mps2 * tau);
  motion.acceleration_mps2 = phase.acceleration_mps2;
  return motion;
}

double SpeedProfile::time_at_distance(double distance_m) const {
  if (distance_m <= 0.0) return 0.0;
  if (distance_m >= length_m_) return duration_s_;
  auto it = std::upper_bound(phases_.begin(), phases_.end(), distance_m,
                             [](double d, const SpeedPhase& p) { return d < p.start_distance_m; });
  const SpeedPhase& phase = *std::prev(it);
  const double d = distance_m - phase.start_distance_m;
  const double v0 = phase.start_speed_mps, acc = phase.acceleration_mps2;
  if (acc == 0.0) return phase.start_time_s + d / v0;
  // Smallest tau >= 0 with v0 tau + acc tau^2 / 2 = d, written to avoid cancellation when v0 >> 0.
  const double discriminant = std::max(0.0, v0 * v0 + 2.0 * acc * d);
  return phase.start_time_s + 2.0 * d / (v0 + std::sqrt(discriminant));
}

}  // namespace deckloc::sim::motion
