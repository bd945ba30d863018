// Stereo visual odometry on the real deck scene: frames rendered in-process by the simulator from
// the nominal scenario (config/scenarios/nominal.yaml) along its true camera trajectory, rendered
// before any timing starts.
//  - BM_VoPair1080p/1 (OpenCV on the calling thread only, as the service runs it; /0 with OpenCV's
//    own workers): extraction of both images + stereo matching + tracking per 1920x1080 pair,
//    process CPU ms per pair (mean, p99, max) and wall ms; targets mean <= 25, p99 <= 40.
//  - BM_VoStages1080p: the same split by stage (ORB both images / stereo / tracking rest).
//  - BM_VoTrajectory540p: VO alone over the first seconds of the run at camera_scale 0.5, ATE
//    after SE(3) alignment against the true camera poses; Arg(1) also runs the local BA of
//    eq. 12 at every keyframe (here synchronously; its time per keyframe is reported).
// Frames and duration: DECKLOC_VO_BENCH_FRAMES (default 60), DECKLOC_VO_ATE_SECONDS (default 15);
// tuning: DECKLOC_VO_LEVELS, DECKLOC_VO_FEATURES, DECKLOC_VO_MIN_FAST (see vo_config()).
//   build-vo/bin/bench_visual_odometry --benchmark_filter=Pair
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "estimation/evaluation/absolute_trajectory_error.hpp"
#include "estimation/evaluation/relative_pose_error.hpp"
#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "estimation/visual_odometry/visual_odometry.hpp"
#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sim_backend/sim_world_state.hpp"

namespace deckloc {
namespace {

using est::vo::StereoFrameView;
using est::vo::VisualOdometry;
using est::vo::VoFrameResult;

struct Rendered {
  std::string error;
  est::vo::StereoIntrinsics K;
  std::vector<cv::Mat> left, right;
  std::vector<double> t;
  std::vector<Eigen::Isometry3d> T_D_c;
};

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::max(1, std::atoi(v)) : fallback;
}

double cpu_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double thread_cpu_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// `frames` consecutive camera frames of the nominal scenario from t0, at camera_scale `scale`.
const Rendered& rendered(double scale, double t0, int frames) {
  static std::map<std::string, std::unique_ptr<Rendered>> cache;
  const std::string key = std::to_string(scale) + "/" + std::to_string(t0) + "/" + std::to_string(frames);
  auto& slot = cache[key];
  if (slot) return *slot;
  slot = std::make_unique<Rendered>();
  Rendered& r = *slot;
  try {
    const app::ServiceConfig cfg =
        app::load_config(std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/nominal.yaml",
                         {"sim.camera_scale=" + std::to_string(scale)});
    const sim::SimWorldState state(app::sim_scenario_of(cfg));
    const sim::StereoCameraModel& camera = state.scenario().camera;
    r.K.fx = camera.fx();
    r.K.fy = camera.fy();
    r.K.cx = camera.cx_px;
    r.K.cy = camera.cy_px;
    r.K.baseline_m = camera.baseline_m;
    sim::StereoRenderer renderer(camera);
    const std::size_t pixels = static_cast<std::size_t>(camera.width_px) * camera.height_px;
    hal::ImageBuffer l(pixels), rr(pixels);
    for (int k = 0; k < frames; ++k) {
      const double t = t0 + k / camera.rate_hz;
      if (t > state.duration_s()) break;
      renderer.render(state.world(), state.sea_at(t), state.T_D_camera(t), state.lighting_at(t),
                      state.sample_seed(7, static_cast<std::uint64_t>(k)), l, rr);
      r.left.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, l.data()).clone());
      r.right.push_back(cv::Mat(camera.height_px, camera.width_px, CV_8UC1, rr.data()).clone());
      r.t.push_back(t);
      r.T_D_c.push_back(state.T_D_camera(t));
    }
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

// The odometry's config; DECKLOC_VO_LEVELS, DECKLOC_VO_FEATURES and DECKLOC_VO_MIN_FAST override
// the ORB pyramid levels, the feature budget per image and the low FAST threshold, for tuning.
est::vo::VisualOdometryConfig vo_config() {
  est::vo::VisualOdometryConfig config;
  config.orb.levels = env_int("DECKLOC_VO_LEVELS", config.orb.levels);
  config.orb.max_features = env_int("DECKLOC_VO_FEATURES", config.orb.max_features);
  config.orb.min_fast_threshold = env_int("DECKLOC_VO_MIN_FAST", config.orb.min_fast_threshold);
  return config;
}

StereoFrameView view_of(const Rendered& r, std::size_t k) {
  StereoFrameView v;
  v.left = r.left[k];
  v.right = r.right[k];
  v.stamp_s = r.t[k];
  return v;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}
double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Arg: OpenCV's worker threads for the duration (0 = its default, 1 = the calling thread only,
// which is how the service's single odometry thread would run it).
struct OpenCvThreads {
  explicit OpenCvThreads(int n) : saved(cv::getNumThreads()) { if (n > 0) cv::setNumThreads(n); }
  ~OpenCvThreads() { cv::setNumThreads(saved); }
  int saved;
};

void BM_VoPair1080p(benchmark::State& state) {
  const Rendered& r = rendered(1.0, 20.0, env_int("DECKLOC_VO_BENCH_FRAMES", 60));
  if (!r.error.empty() || r.left.size() < 2) {
    state.SkipWithError(("nominal scenario did not render: " + r.error).c_str());
    return;
  }
  const OpenCvThreads threads(static_cast<int>(state.range(0)));
  std::unique_ptr<VisualOdometry> vo;
  std::vector<double> cpu_ms, thread_ms, wall_ms;
  std::size_t k = 0;
  int lost = 0, weak = 0, inliers = 0, stereo = 0, features = 0;
  for (auto _ : state) {
    if (k % r.left.size() == 0) {  // a fresh odometry at each pass over the frames
      state.PauseTiming();
      vo = std::make_unique<VisualOdometry>(r.K, vo_config());
      state.ResumeTiming();
    }
    const std::size_t i = k % r.left.size();
    const double c0 = cpu_now_s(), t0 = thread_cpu_now_s(), w0 = wall_now_s();
    const VoFrameResult res = vo->process(view_of(r, i));
    const double c1 = cpu_now_s(), t1 = thread_cpu_now_s(), w1 = wall_now_s();
    benchmark::DoNotOptimize(res.T_w_c);
    if (i > 0) {  // the first frame of a pass only initialises
      cpu_ms.push_back(1e3 * (c1 - c0));
      thread_ms.push_back(1e3 * (t1 - t0));
      wall_ms.push_back(1e3 * (w1 - w0));
      lost += res.health == est::vo::TrackingHealth::kLost;
      weak += res.health == est::vo::TrackingHealth::kWeak;
      inliers += res.inliers;
      stereo += res.stereo_points;
      features += res.features;
    }
    ++k;
  }
  const double n = std::max<double>(1.0, static_cast<double>(cpu_ms.size()));
  state.counters["cpu_ms_mean"] = mean(cpu_ms);
  state.counters["cpu_ms_p99"] = percentile(cpu_ms, 0.99);
  state.counters["cpu_ms_max"] = percentile(cpu_ms, 1.0);
  // The calling thread alone: with /1 all of the odometry's work (OpenCV included) runs on it,
  // so this excludes other threads of the process (idle TBB workers of the renderer's Embree).
  state.counters["thread_cpu_ms_mean"] = mean(thread_ms);
  state.counters["thread_cpu_ms_p99"] = percentile(thread_ms, 0.99);
  state.counters["wall_ms_mean"] = mean(wall_ms);
  state.counters["wall_ms_p99"] = percentile(wall_ms, 0.99);
  state.counters["features"] = features / n;
  state.counters["stereo"] = stereo / n;
  state.counters["inliers"] = inliers / n;
  state.counters["lost"] = lost;
  state.counters["weak"] = weak;
}
BENCHMARK(BM_VoPair1080p)->Arg(1)->Arg(0)->Iterations(120)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VoStages1080p(benchmark::State& state) {
  const Rendered& r = rendered(1.0, 20.0, env_int("DECKLOC_VO_BENCH_FRAMES", 60));
  if (!r.error.empty() || r.left.empty()) {
    state.SkipWithError(("nominal scenario did not render: " + r.error).c_str());
    return;
  }
  const OpenCvThreads threads(static_cast<int>(state.range(0)));
  const est::vo::VisualOdometryConfig config = vo_config();
  est::vo::OrbExtractor extractor(config.orb);
  est::vo::StereoMatcher matcher(config.stereo);
  est::vo::StereoFrame frame;
  est::vo::OrbFeatures right;
  std::vector<double> orb_ms, stereo_ms;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % r.left.size();
    frame.width = r.left[i].cols;
    frame.height = r.left[i].rows;
    const double c0 = cpu_now_s();
    extractor.extract(r.left[i], frame.left);
    extractor.extract(r.right[i], right);
    const double c1 = cpu_now_s();
    matcher.match(r.K, right, frame);
    frame.build_grid(32);
    const double c2 = cpu_now_s();
    orb_ms.push_back(1e3 * (c1 - c0));
    stereo_ms.push_back(1e3 * (c2 - c1));
    benchmark::DoNotOptimize(frame.stereo_count);
  }
  state.counters["orb_both_cpu_ms_mean"] = mean(orb_ms);
  state.counters["orb_both_cpu_ms_p99"] = percentile(orb_ms, 0.99);
  state.counters["stereo_cpu_ms_mean"] = mean(stereo_ms);
  state.counters["stereo_points"] = frame.stereo_count;
}
BENCHMARK(BM_VoStages1080p)->Arg(1)->Iterations(60)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VoTrajectory540p(benchmark::State& state) {
  const int seconds = env_int("DECKLOC_VO_ATE_SECONDS", 15);
  const Rendered& r = rendered(0.5, 0.0, 30 * seconds);
  if (!r.error.empty() || r.left.size() < 3) {
    state.SkipWithError(("nominal scenario did not render: " + r.error).c_str());
    return;
  }
  const bool with_ba = state.range(0) != 0;
  const OpenCvThreads threads(1);
  for (auto _ : state) {
    VisualOdometry vo(r.K, vo_config());
    std::vector<est::AssociatedPose> pairs;
    std::vector<double> cpu_ms, ba_ms;
    int lost = 0, weak = 0, keyframes = 0;
    double ba_rms_before = 0.0, ba_rms_after = 0.0;
    for (std::size_t i = 0; i < r.left.size(); ++i) {
      const double c0 = cpu_now_s();
      const VoFrameResult res = vo.process(view_of(r, i));
      cpu_ms.push_back(1e3 * (cpu_now_s() - c0));
      lost += res.health == est::vo::TrackingHealth::kLost;
      weak += res.health == est::vo::TrackingHealth::kWeak;
      if (res.health != est::vo::TrackingHealth::kLost)
        pairs.push_back({r.t[i], r.T_D_c[i], res.T_w_c});  // est world = first camera frame
      if (res.keyframe_inserted) {
        ++keyframes;
        if (with_ba && i > 0) {
          const double b0 = cpu_now_s();
          const est::vo::LocalBaResult ba = est::vo::solve_local_ba(vo.local_ba_problem(), vo.config().local_ba);
          vo.apply_local_ba(ba);
          ba_ms.push_back(1e3 * (cpu_now_s() - b0));
          ba_rms_before += ba.initial_rms;
          ba_rms_after += ba.final_rms;
        }
      }
    }
    const est::AbsoluteTrajectoryError ate = est::compute_absolute_trajectory_error(pairs);
    const Eigen::Vector3d travelled = r.T_D_c.back().translation() - r.T_D_c.front().translation();
    // Unaligned, with the estimate anchored at the true first pose: the end-point drift.
    const Eigen::Isometry3d end_est = r.T_D_c.front() * pairs.back().est_pose;
    state.counters["frames"] = static_cast<double>(r.left.size());
    state.counters["distance_m"] = travelled.norm();
    state.counters["ate_aligned_rmse_m"] = ate.aligned.position_m.rmse;
    state.counters["ate_aligned_max_m"] = ate.aligned.position_m.max;
    // -1 when the path is too straight to pin the alignment's roll about it (not reported then).
    state.counters["rot_aligned_rmse_deg"] = ate.aligned.rotation_deg.count > 0 ? ate.aligned.rotation_deg.rmse : -1.0;
    state.counters["end_drift_pct"] =
        100.0 * (end_est.translation() - pairs.back().gt_pose.translation()).norm() / std::max(1e-9, travelled.norm());
    const est::RelativePoseError rpe = est::compute_relative_pose_error(pairs);
    state.counters["drift_per_10m_pct"] = est::mean_translation_percent(rpe, 10.0).value_or(-1.0);
    state.counters["lost"] = lost;
    state.counters["weak"] = weak;
    state.counters["keyframes"] = keyframes;
    state.counters["cpu_ms_mean"] = mean(cpu_ms);
    state.counters["cpu_ms_p99"] = percentile(cpu_ms, 0.99);
    if (with_ba) {
      state.counters["ba_cpu_ms_mean"] = mean(ba_ms);
      state.counters["ba_cpu_ms_max"] = percentile(ba_ms, 1.0);
      state.counters["ba_rms_before"] = ba_ms.empty() ? 0.0 : ba_rms_before / static_cast<double>(ba_ms.size());
      state.counters["ba_rms_after"] = ba_ms.empty() ? 0.0 : ba_rms_after / static_cast<double>(ba_ms.size());
    }
  }
}
BENCHMARK(BM_VoTrajectory540p)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace deckloc

BENCHMARK_MAIN();
