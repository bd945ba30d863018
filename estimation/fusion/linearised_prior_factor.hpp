#pragma once
// What the fixed-lag window keeps of everything it has marginalised: a Gaussian over the oldest
// node and the sensors' poses at it, linearised at their values when they were marginalised
// (sliding_window_graph.hpp).
#include <ceres/cost_function.h>

#include <Eigen/Core>

#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

// The largest linearised prior: the oldest node and one pose per sensor at it.
inline constexpr int kMaxPriorBlocks = 3;
using PriorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 * kMaxPriorBlocks, 6 * kMaxPriorBlocks>;
using PriorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 * kMaxPriorBlocks, 1>;
using PriorSlots = Eigen::Matrix<double, 6 * kMaxPriorBlocks, 6 * kMaxPriorBlocks>;
using PriorSlotVector = Eigen::Matrix<double, 6 * kMaxPriorBlocks, 1>;

// The prior's cost function over `blocks` (1 to kMaxPriorBlocks) pose blocks, added in order
// (linearised_prior_factor.cpp).
ceres::CostFunction* linearised_prior(int blocks, const double* linearisation_points, const PriorMatrix& L,
                                      const PriorVector& r0);

}  // namespace deckloc::est::fusion
