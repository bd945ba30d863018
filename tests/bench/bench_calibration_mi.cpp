// Cost of the mutual-information extrinsic calibration (paper §2.2) on one simulated frame of the
// nominal scenario (sweep 50, t = 5 s; the frame of the unit test): one MI evaluation (project,
// bin, smooth, eqs. 2-6) and one full coarse-to-fine optimisation (eq. 7) from a start 10 cm /
// 3 degrees off the true extrinsic. Issue 6's target: an MI update within 50 ms. OpenCV runs on
// the calling thread only (as the service's low-priority calibration task would), so the CPU time
// google benchmark reports is the one core's cost. Arg = camera scale in percent (50 = 960x540,
// 100 = the paper's 1920x1080).
//   build/bin/bench_calibration_mi
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "estimation/calibration/mutual_information_calibration.hpp"
#include "estimation/calibration/mutual_information_objective.hpp"
#include "tests/unit/calibration_sim_frame.hpp"

namespace deckloc {
namespace {

constexpr int kSweep = 50;
constexpr double kDeg = M_PI / 180.0;

const test::SimCalibrationFrame& frame_at_scale(int percent) {
  static std::map<int, std::unique_ptr<test::SimCalibrationFrame>> cache;
  auto& slot = cache[percent];
  if (!slot) {
    slot = std::make_unique<test::SimCalibrationFrame>(test::simulated_calibration_frame(
        "nominal", kSweep, {"sim.camera_scale=" + std::to_string(percent / 100.0)}));
  }
  return *slot;
}

// The start of the unit test's first case: 10 cm and 3 degrees off, spread over all axes.
est::Isometry3 start_of(const test::SimCalibrationFrame& f) {
  Eigen::Matrix<double, 6, 1> x;
  x << 1, 1, 1, 1, 1, 1;
  x.head<3>() = 0.10 * x.head<3>().normalized();
  x.tail<3>() = 3.0 * kDeg * x.tail<3>().normalized();
  return est::calib::perturbed_extrinsic(f.true_T_camera_lidar, x);
}

void BM_MiEvaluation(benchmark::State& state) {
  cv::setNumThreads(1);
  const test::SimCalibrationFrame& f = frame_at_scale(static_cast<int>(state.range(0)));
  const std::vector<est::calib::CalibrationFrame> frames = {f.frame};
  const est::calib::MutualInformationConfig config;
  const est::calib::SearchLevel& fine = config.levels.back();
  est::calib::MutualInformationObjective objective(frames, f.intrinsics, fine.histogram, fine.image_blur_sigma_px,
                                                   config.min_depth_m);
  const est::Isometry3 T = start_of(f);
  est::calib::MutualInformationValue v;
  for (auto _ : state) {
    v = objective.evaluate(T);
    benchmark::DoNotOptimize(v.mutual_information);
  }
  state.counters["points"] = v.projected_points;
}
BENCHMARK(BM_MiEvaluation)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_MiCalibration(benchmark::State& state) {
  cv::setNumThreads(1);
  const test::SimCalibrationFrame& f = frame_at_scale(static_cast<int>(state.range(0)));
  const std::vector<est::calib::CalibrationFrame> frames = {f.frame};
  const est::Isometry3 start = start_of(f);
  est::calib::MutualInformationResult r;
  for (auto _ : state) {
    r = est::calib::calibrate_by_mutual_information(frames, f.intrinsics, start);
    benchmark::DoNotOptimize(r.mutual_information);
  }
  const Eigen::Vector3d dt = r.T_camera_lidar.translation() - f.true_T_camera_lidar.translation();
  const Eigen::AngleAxisd dr(r.T_camera_lidar.linear() * f.true_T_camera_lidar.linear().transpose());
  state.counters["points"] = r.points_used;
  state.counters["iterations"] = r.iterations;
  state.counters["evaluations"] = r.evaluations;
  state.counters["err_t_max_cm"] = 100.0 * dt.cwiseAbs().maxCoeff();
  state.counters["err_r_max_deg"] = (dr.angle() * dr.axis()).cwiseAbs().maxCoeff() / kDeg;
  if (!r.ok()) state.SkipWithError(r.message.c_str());
}
BENCHMARK(BM_MiCalibration)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deckloc

BENCHMARK_MAIN();
