// The local BA hand-off of VisualOdometry (local_ba_problem / apply_local_ba) as the service's BA
// task uses it: a result is applied only to the map version it was computed on, keyframes and
// points evicted meanwhile are skipped, and what was added after the snapshot moves with the
// correction of the newest adjusted keyframe.
#include <gtest/gtest.h>

#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "estimation/visual_odometry/visual_odometry.hpp"
#include "visual_odometry_rendered_deck.hpp"

namespace deckloc::est::vo {
namespace {

using namespace test;  // NOLINT: the rendered deck's helpers

// A keyframe every second frame, so a few frames fill a small window.
VisualOdometryConfig frequent_keyframes(int max_keyframes) {
  VisualOdometryConfig c;
  c.keyframe.max_frames_between = 2;
  c.keyframe.min_frames_between = 2;
  c.max_keyframes = max_keyframes;
  c.max_map_points = max_keyframes * c.keyframe.max_new_points;
  return c;
}

// A hand-made result: every adjusted keyframe and point of `problem` moved by `D` (what a BA that
// found the window off by D would return), points additionally shifted by `point_shift`.
LocalBaResult moved_result(const LocalBaProblem& problem, const Eigen::Isometry3d& D,
                           const Eigen::Vector3d& point_shift = Eigen::Vector3d::Zero()) {
  LocalBaResult r;
  r.snapshot = problem.snapshot;
  r.keyframes = problem.keyframes;
  for (LocalBaKeyframe& k : r.keyframes) {
    k.observations.clear();
    if (!k.fixed) k.T_w_c = D * k.T_w_c;
  }
  r.points = problem.points;
  for (LocalBaPoint& p : r.points) p.p_w = D * p.p_w + point_shift;
  r.point_inlier.assign(r.points.size(), 1);
  r.usable = true;
  return r;
}

Eigen::Isometry3d small_correction() {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  D.translation() = Eigen::Vector3d(0.01, -0.005, 0.003);
  return D;
}

TEST(VisualOdometryLocalBaHandoff, AResultIsAppliedOnceToTheMapItWasComputedOn) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()), frequent_keyframes(8));
  for (int k = 0; k < 4; ++k) vo.process(view(seq, k, k / kRate));
  const LocalBaProblem problem = vo.local_ba_problem();
  ASSERT_GE(problem.keyframes.size(), 2u);
  const LocalBaResult result = solve_local_ba(problem, vo.config().local_ba);
  ASSERT_TRUE(result.usable);
  EXPECT_LE(result.final_rms, result.initial_rms);
  const std::uint64_t version = vo.map_version();
  EXPECT_EQ(vo.apply_local_ba(result), LocalBaOutcome::kApplied);
  EXPECT_EQ(vo.map_version(), version + 1);
  // The same result again was computed on the map before it: stale, and the map is unchanged.
  const Eigen::Vector3d p = vo.map().point(problem.points.front().slot).p_w;
  EXPECT_EQ(vo.apply_local_ba(moved_result(problem, small_correction())), LocalBaOutcome::kStale);
  EXPECT_EQ(vo.map().point(problem.points.front().slot).p_w, p);
  LocalBaResult unusable = solve_local_ba(vo.local_ba_problem(), vo.config().local_ba);
  unusable.usable = false;
  EXPECT_EQ(vo.apply_local_ba(unusable), LocalBaOutcome::kUnusable);
}

TEST(VisualOdometryLocalBaHandoff, ANewMapMakesAnOldResultStale) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()), frequent_keyframes(8));
  for (int k = 0; k < 3; ++k) vo.process(view(seq, k, k / kRate));
  const LocalBaProblem problem = vo.local_ba_problem();
  vo.reset_to(seq.T_D_c[3]);
  vo.process(view(seq, 3, 3 / kRate));  // a new map at the hint
  EXPECT_EQ(vo.apply_local_ba(moved_result(problem, small_correction())), LocalBaOutcome::kStale);
}

TEST(VisualOdometryLocalBaHandoff, KeyframesAfterTheSnapshotMoveWithTheCorrection) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()), frequent_keyframes(8));
  int k = 0;
  for (; k < 4; ++k) vo.process(view(seq, k, k / kRate));
  const LocalBaProblem problem = vo.local_ba_problem();
  // Tracking goes on while the BA "runs": one more keyframe at least.
  long newest = problem.snapshot.newest_sequence;
  VoFrameResult last;
  for (; k < 7; ++k) last = vo.process(view(seq, k, k / kRate));
  std::vector<int> later;
  for (int s = 0; s < vo.map().keyframe_capacity(); ++s)
    if (vo.map().keyframe(s).used && vo.map().keyframe(s).sequence > newest) later.push_back(s);
  ASSERT_FALSE(later.empty());
  const int kf = later.back();
  const Eigen::Isometry3d T_before = vo.map().keyframe(kf).T_w_c;
  const int created = vo.map().keyframe(kf).created_points.front();
  const Eigen::Vector3d p_before = vo.map().point(created).p_w;

  const Eigen::Isometry3d D = small_correction();
  ASSERT_EQ(vo.apply_local_ba(moved_result(problem, D)), LocalBaOutcome::kApplied);
  EXPECT_TRUE(vo.map().keyframe(kf).T_w_c.isApprox(D * T_before, 1e-12));
  EXPECT_TRUE(vo.map().point(created).p_w.isApprox(D * p_before, 1e-12));
  // The whole map and the tracking pose moved as one: tracking goes on, ok, with the pose now in
  // the corrected frame, and the motion reported runs from the pose reported before the
  // correction to it, so that the motions compose to the reported trajectory (jump included).
  const VoFrameResult r = vo.process(view(seq, k, k / kRate));
  ASSERT_EQ(r.health, TrackingHealth::kOk) << to_string(r.reason);
  const Eigen::Isometry3d truth = D * (seq.T_D_c[0].inverse() * seq.T_D_c[static_cast<std::size_t>(k)]);
  EXPECT_LT((r.T_w_c.translation() - truth.translation()).norm(), 0.03);
  EXPECT_TRUE((last.T_w_c * r.T_prev_curr).isApprox(r.T_w_c, 1e-9));
  const Eigen::Isometry3d truth_step = seq.T_D_c[static_cast<std::size_t>(k - 1)].inverse() * seq.T_D_c[static_cast<std::size_t>(k)];
  const Eigen::Isometry3d corrected_step = last.T_w_c.inverse() * D * last.T_w_c * truth_step;
  EXPECT_LT((r.T_prev_curr.translation() - corrected_step.translation()).norm(), 0.01);
  // The next frame's motion is a plain step again.
  const VoFrameResult next = vo.process(view(seq, k + 1, (k + 1) / kRate));
  ASSERT_EQ(next.health, TrackingHealth::kOk) << to_string(next.reason);
  const Eigen::Isometry3d next_step = seq.T_D_c[static_cast<std::size_t>(k)].inverse() * seq.T_D_c[static_cast<std::size_t>(k + 1)];
  EXPECT_LT((next.T_prev_curr.translation() - next_step.translation()).norm(), 0.01);
}

TEST(VisualOdometryLocalBaHandoff, PointsEvictedWhileTheBaRanAreLeftAlone) {
  const RenderedSequence& seq = deck_run();
  VisualOdometry vo(intrinsics_of(small_camera()), frequent_keyframes(2));  // a window of two
  int k = 0;
  for (; k < 3; ++k) vo.process(view(seq, k, k / kRate));
  const LocalBaProblem problem = vo.local_ba_problem();
  for (; k < 9; ++k) vo.process(view(seq, k, k / kRate));  // every keyframe of the snapshot evicted
  for (const LocalBaKeyframe& s : problem.keyframes)
    ASSERT_NE(vo.map().keyframe(s.slot).sequence, s.sequence) << "keyframe still in the window";
  std::vector<Eigen::Vector3d> before;
  for (const LocalBaPoint& p : problem.points) before.push_back(vo.map().point(p.slot).p_w);
  std::vector<Eigen::Isometry3d> poses;
  for (int s = 0; s < vo.map().keyframe_capacity(); ++s) poses.push_back(vo.map().keyframe(s).T_w_c);
  // A result that would move every point by 1 m: none of its points exist any more (slots reused
  // with a new generation), so nothing moves; no adjusted keyframe exists, so no correction.
  ASSERT_EQ(vo.apply_local_ba(moved_result(problem, Eigen::Isometry3d::Identity(), Eigen::Vector3d(1, 0, 0))),
            LocalBaOutcome::kApplied);
  for (std::size_t i = 0; i < problem.points.size(); ++i) {
    EXPECT_EQ(vo.map().point(problem.points[i].slot).p_w, before[i]) << "point slot " << problem.points[i].slot;
  }
  for (int s = 0; s < vo.map().keyframe_capacity(); ++s) EXPECT_TRUE(vo.map().keyframe(s).T_w_c.isApprox(poses[static_cast<std::size_t>(s)]));
}

}  // namespace
}  // namespace deckloc::est::vo
