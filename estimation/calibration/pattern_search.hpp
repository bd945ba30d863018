#pragma once
// Derivative-free maximisation by a deterministic compass (pattern) search: poll the 2n
// neighbours x +- step_i e_i, move to the best one that improves, and halve (step_shrink) every
// step when none does. It needs no gradient, so it suits the MI cost, which is piecewise smooth at
// best (points enter and leave the image, the histogram is finite), and it is reproducible.
#include <functional>

#include <Eigen/Core>

#include "estimation/calibration/mutual_information_config.hpp"

namespace deckloc::est::calib {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct PatternSearchResult {
  Vector6 x = Vector6::Zero();
  double value = 0.0;
  int iterations = 0;   // polls
  int evaluations = 0;  // calls of the function, the start included
  bool converged = false;  // every step shrank below its final size (not the iteration limit)
};

// `f` returns the value to maximise; -infinity marks a point that must not be taken.
PatternSearchResult maximise_by_pattern_search(const std::function<double(const Vector6&)>& f,
                                               const Vector6& start, const Vector6& initial_step,
                                               const Vector6& final_step,
                                               const PatternSearchConfig& config);

}  // namespace deckloc::est::calib
