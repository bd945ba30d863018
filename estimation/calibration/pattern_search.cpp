#include "estimation/calibration/pattern_search.hpp"

namespace deckloc::est::calib {

PatternSearchResult maximise_by_pattern_search(const std::function<double(const Vector6&)>& f,
                                               const Vector6& start, const Vector6& initial_step,
                                               const Vector6& final_step,
                                               const PatternSearchConfig& config) {
  PatternSearchResult r;
  r.x = start;
  r.value = f(start);
  r.evaluations = 1;
  Vector6 step = initial_step;
  while (r.iterations < config.max_iterations) {
    if ((step.array() < final_step.array()).all()) {
      r.converged = true;
      break;
    }
    ++r.iterations;
    Vector6 best_x = r.x;
    double best_value = r.value + config.min_improvement;
    bool improved = false;
    for (int axis = 0; axis < 6; ++axis) {
      if (step[axis] < final_step[axis]) continue;  // this axis is already resolved
      for (double sign : {1.0, -1.0}) {
        Vector6 candidate = r.x;
        candidate[axis] += sign * step[axis];
        const double value = f(candidate);
        ++r.evaluations;
        if (value > best_value) {
          best_value = value;
          best_x = candidate;
          improved = true;
        }
      }
    }
    if (improved) {
      r.x = best_x;
      r.value = best_value;
    } else {
      step *= config.step_shrink;
    }
  }
  return r;
}

}  // namespace deckloc::est::calib
