// The linearised prior's automatic differentiation lives here, instantiated once: in the header,
// every file that included it paid ~8 s of compile time for the three block counts.
#include "estimation/fusion/linearised_prior_factor.hpp"

#include <ceres/autodiff_cost_function.h>

namespace deckloc::est::fusion {
namespace {

// What marginalisation leaves behind, as a Gaussian over the tangent δ = [x_1 ⊟ x̄_1; …] of
// kBlocks poses at their linearisation points x̄: cost ½δᵀHδ + gᵀδ = ½‖L·δ + L⁻ᵀg‖² + const
// (H = LᵀL). Fixed-size automatic differentiation per block count: the dynamic kind, with its
// passes over 7-parameter strides, made the whole update several times slower.
template <int kBlocks>
struct LinearisedPriorFactor {
  LinearisedPriorFactor(const double* linearisation_points, const PriorMatrix& sqrt_information,
                        const PriorVector& offset)
      : L(sqrt_information.template topLeftCorner<6 * kBlocks, 6 * kBlocks>()),
        r0(offset.template head<6 * kBlocks>()) {
    for (int i = 0; i < kBlocks * kPoseParams; ++i) x_bar[i] = linearisation_points[i];
  }

  template <typename T>
  bool evaluate(const T* const* x, T* residual) const {
    const RightPerturbedPose manifold;
    Eigen::Matrix<T, 6 * kBlocks, 1> delta;
    for (int b = 0; b < kBlocks; ++b) {
      T bar[kPoseParams];
      for (int i = 0; i < kPoseParams; ++i) bar[i] = T(x_bar[b * kPoseParams + i]);
      manifold.Minus(x[b], bar, delta.data() + 6 * b);
    }
    Eigen::Map<Eigen::Matrix<T, 6 * kBlocks, 1>> r(residual);
    r = L.template cast<T>() * delta + r0.template cast<T>();
    return true;
  }
  template <typename T>
  bool operator()(const T* x0, T* residual) const {
    const T* x[] = {x0};
    return evaluate(x, residual);
  }
  template <typename T>
  bool operator()(const T* x0, const T* x1, T* residual) const {
    const T* x[] = {x0, x1};
    return evaluate(x, residual);
  }
  template <typename T>
  bool operator()(const T* x0, const T* x1, const T* x2, T* residual) const {
    const T* x[] = {x0, x1, x2};
    return evaluate(x, residual);
  }

  Eigen::Matrix<double, 6 * kBlocks, 6 * kBlocks> L;
  Eigen::Matrix<double, 6 * kBlocks, 1> r0;
  double x_bar[kPoseParams * kBlocks] = {};
};

}  // namespace

ceres::CostFunction* linearised_prior(int blocks, const double* linearisation_points, const PriorMatrix& L,
                                      const PriorVector& r0) {
  switch (blocks) {
    case 1:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<1>, 6, kPoseParams>(
          new LinearisedPriorFactor<1>(linearisation_points, L, r0));
    case 2:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<2>, 12, kPoseParams, kPoseParams>(
          new LinearisedPriorFactor<2>(linearisation_points, L, r0));
    default:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<3>, 18, kPoseParams, kPoseParams, kPoseParams>(
          new LinearisedPriorFactor<3>(linearisation_points, L, r0));
  }
}

}  // namespace deckloc::est::fusion
