#pragma once
// Motion deskew (§3.2, "every point carries its time offset in the sweep"). Under constant
// velocity the lidar moves by `motion` = T_{L(0) L(T)} over one sweep of duration T; a point
// captured at offset tau is brought into the sweep-start frame by the fraction s = tau / T of that
// motion: rotation slerped from identity, translation scaled linearly.
#include <vector>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/feature_set.hpp"

namespace deckloc::est::lo {

// T_{L(0) L(s T)} for s in [0, 1].
Eigen::Isometry3d interpolate_motion(const Eigen::Isometry3d& motion, double s);

// p = T_{L(0) L(tau)} * raw for every feature; `motion` spans one sweep of `duration_s`.
void deskew(std::vector<Feature>& features, const Eigen::Isometry3d& motion, double duration_s);
void deskew(FeatureSet& set, const Eigen::Isometry3d& motion, double duration_s);

}  // namespace deckloc::est::lo
