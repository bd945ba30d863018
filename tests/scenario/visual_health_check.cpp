// Checks the visual odometry's health and pose around one degradation of a service run (issue 5:
// "health goes to weak/lost within 0.5 s of the degradation and back to ok after it ends; no pose
// jump on recovery"). Reads the run's health.csv, vo.tum and groundtruth.tum; prints the figures
// and exits 1 when a bound is exceeded (2 on unusable input). Used by visual_odometry_scenario.cmake.
//
//   visual_health_check OUT_DIR START_S END_S MAX_FLAG_DELAY_S MAX_RECOVERY_DELAY_S
//                       MAX_STEP_JUMP_M MAX_GAP_ERROR_M
//
// Definitions (times are the frames' capture times):
//   flag delay      first health row of visual_odometry with state weak|lost at or after START_S,
//                   minus START_S; the state in effect just before START_S must be ok.
//   recovery delay  first row with state ok at or after END_S (t_r), minus END_S; no row after it
//                   may leave ok again within kStableAfterRecoveryS.
//   step jump       over every pair of consecutive vo.tum poses (a, b) with b in [END_S, t_r + 1 s]:
//                   |translation(T_vo(a)^-1 T_vo(b)) - translation(T_gt(a)^-1 T_gt(b))|, the error
//                   of one frame's reported motion in the body frame; the largest. A pose that
//                   snaps at recovery shows here, independent of the frames' origins.
//   gap error       the same for a = the last vo.tum pose before START_S and b = t_r: the error of
//                   the motion reported across the whole degradation (dead-reckoning plus what the
//                   recovery corrected), which a recovery that re-anchors at a wrong place shows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "firmware_app/output/tum_trajectory_io.hpp"

namespace {

using deckloc::est::TimedPose;
using deckloc::est::Trajectory;

constexpr double kStableAfterRecoveryS = 2.0;
constexpr double kStepWindowAfterRecoveryS = 1.0;
constexpr double kNormalWindowS = 5.0;

struct HealthRow {
  double t;
  std::string state;
  std::string reason;
};

std::vector<HealthRow> read_vo_health(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<HealthRow> rows;
  std::string line;
  std::getline(in, line);  // header stamp_s,sensor,state,reason
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, sensor, state;
    std::getline(s, t, ',');
    std::getline(s, sensor, ',');
    std::getline(s, state, ',');
    if (sensor != "visual_odometry") continue;
    std::string reason;
    std::getline(s, reason);
    rows.push_back({std::stod(t), state, reason});
  }
  return rows;
}

// Ground truth at time t, interpolated (linear position, slerp rotation) between its samples.
Eigen::Isometry3d at(const Trajectory& tr, double t) {
  if (tr.empty() || t < tr.front().t || t > tr.back().t) throw std::runtime_error("time outside ground truth");
  std::size_t hi = 1;
  while (hi < tr.size() && tr[hi].t < t) ++hi;
  if (hi >= tr.size()) return tr.back().T;
  const TimedPose& a = tr[hi - 1];
  const TimedPose& b = tr[hi];
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(a.T.linear()).slerp(s, Eigen::Quaterniond(b.T.linear())).toRotationMatrix();
  T.translation() = (1.0 - s) * a.T.translation() + s * b.T.translation();
  return T;
}

double motion_error(const Trajectory& gt, const TimedPose& a, const TimedPose& b) {
  const Eigen::Vector3d vo = (a.T.inverse() * b.T).translation();
  const Eigen::Vector3d truth = (at(gt, a.t).inverse() * at(gt, b.t)).translation();
  return (vo - truth).norm();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: %s OUT_DIR START_S END_S MAX_FLAG_DELAY_S MAX_RECOVERY_DELAY_S "
                         "MAX_STEP_JUMP_M MAX_GAP_ERROR_M\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const double start = std::atof(argv[2]), end = std::atof(argv[3]);
  const double max_flag = std::atof(argv[4]), max_recovery = std::atof(argv[5]);
  const double max_step = std::atof(argv[6]), max_gap = std::atof(argv[7]);
  try {
    const std::vector<HealthRow> health = read_vo_health(dir + "/health.csv");
    const Trajectory vo = deckloc::app::read_tum_trajectory(dir + "/vo.tum");
    const Trajectory gt = deckloc::app::read_tum_trajectory(dir + "/groundtruth.tum");
    bool failed = false;
    auto fail = [&](const std::string& what) {
      std::printf("FAIL: %s\n", what.c_str());
      failed = true;
    };

    // Flag delay.
    std::string before = "none";
    const HealthRow* flag = nullptr;
    for (const HealthRow& h : health) {
      if (h.t < start) before = h.state;
      else if (h.state != "ok") { flag = &h; break; }
    }
    if (before != "ok") fail("health before the degradation is '" + before + "', not ok");
    if (!flag) {
      fail("health never left ok after the degradation started");
    } else {
      std::printf("flag delay %.3f s: %.3f %s %s\n", flag->t - start, flag->t, flag->state.c_str(), flag->reason.c_str());
      if (flag->t - start > max_flag) fail("health left ok too late");
    }

    // Recovery delay, and no relapse just after it.
    std::optional<double> t_ok;
    for (const HealthRow& h : health) {
      if (h.t < end) continue;
      if (!t_ok && h.state == "ok") t_ok = h.t;
      else if (t_ok && h.state != "ok" && h.t < *t_ok + kStableAfterRecoveryS)
        fail("health left ok again at " + std::to_string(h.t) + " s: " + h.state + " " + h.reason);
    }
    // The state in effect at END_S may already be ok (a degradation that ended early for VO).
    if (!t_ok) {
      std::string last = "none";
      for (const HealthRow& h : health) if (h.t < end) last = h.state;
      if (last == "ok") t_ok = end;
    }
    if (!t_ok) {
      fail("health never returned to ok after the degradation ended");
      return 1;
    }
    std::printf("recovery delay %.3f s (ok at %.3f s)\n", *t_ok - end, *t_ok);
    if (*t_ok - end > max_recovery) fail("health returned to ok too late");

    // Step jump around the recovery, and the error across the gap.
    double worst_step = 0.0, worst_step_t = 0.0;
    const TimedPose* last_before = nullptr;
    const TimedPose* recovered = nullptr;
    for (std::size_t i = 0; i < vo.size(); ++i) {
      if (vo[i].t < start) last_before = &vo[i];
      if (!recovered && vo[i].t >= *t_ok - 1e-9) recovered = &vo[i];
      if (i == 0 || vo[i].t < end || vo[i].t > *t_ok + kStepWindowAfterRecoveryS) continue;
      const double e = motion_error(gt, vo[i - 1], vo[i]);
      if (e > worst_step) { worst_step = e; worst_step_t = vo[i].t; }
    }
    if (!last_before || !recovered) {
      fail("vo.tum does not cover the degradation");
      return 1;
    }
    // For comparison (not checked): the same figure over the seconds of normal tracking before.
    double normal_step = 0.0;
    for (std::size_t i = 1; i < vo.size(); ++i)
      if (vo[i].t >= start - kNormalWindowS && vo[i].t < start) normal_step = std::max(normal_step, motion_error(gt, vo[i - 1], vo[i]));
    std::printf("step jump %.4f m (largest frame motion error in [%.2f, %.2f] s, at %.3f s; %.4f m in the %.0f s "
                "before the degradation)\n", worst_step, end, *t_ok + kStepWindowAfterRecoveryS, worst_step_t,
                normal_step, kNormalWindowS);
    if (worst_step > max_step) fail("pose jump on recovery");
    const double gap = motion_error(gt, *last_before, *recovered);
    const double travelled = (at(gt, last_before->t).translation() - at(gt, recovered->t).translation()).norm();
    std::printf("gap error %.4f m over %.2f m travelled from %.3f to %.3f s\n", gap, travelled, last_before->t,
                recovered->t);
    if (gap > max_gap) fail("motion across the degradation wrong");
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "visual_health_check: %s\n", e.what());
    return 2;
  }
}
