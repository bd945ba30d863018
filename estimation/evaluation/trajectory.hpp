#pragma once
// A trajectory as the evaluation sees it: timed poses of the body in some world frame, in time
// order. Ground truth and estimate each have their own world frame; relating the two is the job
// of the association (time) and of the ATE alignment (space).
#include <Eigen/Geometry>
#include <vector>

namespace deckloc::est {

struct TimedPose {
  double t;             // seconds, the TUM timestamp (same clock for gt and estimate)
  Eigen::Isometry3d T;  // T_world_body: maps body points into the trajectory's world frame
};

using Trajectory = std::vector<TimedPose>;

}  // namespace deckloc::est
