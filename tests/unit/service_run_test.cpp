// The service end to end on a small synthetic sequence replayed through the KITTI backend:
// lock-step determinism, no drops in lock-step, real-time pacing, clean stop, partial sensors,
// a corrupt sample mid-run.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "firmware_app/service/service.hpp"
#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/synthetic/synthetic_sequence.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 20;

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class ServiceRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("deckloc_service_test_" + std::to_string(getpid())));
    fs::create_directories(*root_);
    sim::SyntheticSequenceOptions o;
    o.frame_count = kFrames;
    o.camera.width = 320;
    o.camera.height = 240;
    o.camera.focal_px = 250;
    sim::write_synthetic_sequence(o, (*root_ / "seq").string());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static ServiceConfig config(std::vector<std::string> extra = {}) {
    std::vector<std::string> o = {"replay.sequence_dir=" + (*root_ / "seq").string(),
                                  "loop.lock_memory=false"};
    o.insert(o.end(), extra.begin(), extra.end());
    return load_config(std::string(DECKLOC_SOURCE_DIR) + "/config/synthetic.yaml", o);
  }

  static fs::path out(const std::string& name) {
    const fs::path p = *root_ / name;
    fs::create_directories(p);
    return p;
  }

  static RunReport run(const ServiceConfig& cfg, const fs::path& out_dir,
                       const std::atomic<bool>& stop) {
    auto backend = open_backend(cfg);
    return run_service(cfg, *backend, out_dir.string(), stop);
  }
  static RunReport run(const ServiceConfig& cfg, const fs::path& out_dir) {
    std::atomic<bool> never{false};
    return run(cfg, out_dir, never);
  }

  static fs::path* root_;
};
fs::path* ServiceRun::root_ = nullptr;

std::uint64_t activations(const RunReport& r, const char* task) {
  for (const auto& t : r.tasks) {
    if (t.name == task) return t.activations;
  }
  return 0;
}

TEST_F(ServiceRun, LockStepReplaysEverySampleInOrder) {
  const RunReport r = run(config(), out("all"));
  EXPECT_TRUE(r.acquisition.input_ended);
  EXPECT_TRUE(r.drained);
  EXPECT_TRUE(r.task_errors.empty());
  EXPECT_EQ(r.acquisition.sensors[0].samples, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(r.acquisition.sensors[1].samples, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(r.acquisition.sensors[3].samples, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(activations(r, "visual_odometry"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(activations(r, "lidar_odometry"), static_cast<std::uint64_t>(kFrames));
  const est::Trajectory gt = read_tum_trajectory((out("all") / "groundtruth.tum").string());
  EXPECT_EQ(gt.size(), static_cast<std::size_t>(kFrames));
}

// Same input, same config: byte-identical outputs (timing files hold measurements of this
// machine and are excluded by nature).
TEST_F(ServiceRun, LockStepIsDeterministic) {
  const RunReport a = run(config(), out("det_a"));
  const RunReport b = run(config(), out("det_b"));
  for (const char* file : {"groundtruth.tum", "health.csv"}) {
    const std::string fa = read_file(out("det_a") / file), fb = read_file(out("det_b") / file);
    EXPECT_FALSE(fa.empty()) << file;
    EXPECT_EQ(fa, fb) << file;
  }
  EXPECT_EQ(a.output_records, b.output_records);
  // timing.csv has one row per activation in the same order; only the measured times differ.
  auto first_columns = [](const std::string& csv) {
    std::stringstream in(csv), out;
    std::string line;
    while (std::getline(in, line)) out << line.substr(0, line.find(',', line.find(',') + 1)) << '\n';
    return out.str();
  };
  EXPECT_EQ(first_columns(read_file(out("det_a") / "timing.csv")),
            first_columns(read_file(out("det_b") / "timing.csv")));
}

// loop.pin_threads=false (the scenario checks, run side by side): the configured cpus are not
// applied to any task thread.
TEST_F(ServiceRun, PinThreadsOffLeavesEveryThreadUnpinned) {
  const RunReport pinned = run(config(), out("pinned"));
  bool any_pinned = false;
  for (const ThreadReport& t : pinned.threads) any_pinned = any_pinned || t.config.cpu >= 0;
  EXPECT_TRUE(any_pinned);  // the configured placement pins some
  const RunReport r = run(config({"loop.pin_threads=false"}), out("unpinned"));
  ASSERT_EQ(r.threads.size(), pinned.threads.size());
  for (const ThreadReport& t : r.threads) EXPECT_EQ(t.config.cpu, -1) << t.config.name;
}

TEST_F(ServiceRun, LockStepNeverDropsEvenWithTinyQueues) {
  const RunReport r = run(config({"capacity.camera_queue=1", "capacity.lidar_queue=1",
                                  "capacity.stereo_frame_pool=3", "capacity.lidar_scan_pool=3",
                                  "capacity.output_queue=1"}),
                          out("tiny"));
  for (const auto& q : r.queues) EXPECT_EQ(q.dropped, 0u);
  EXPECT_EQ(activations(r, "visual_odometry"), static_cast<std::uint64_t>(kFrames));
}

TEST_F(ServiceRun, PoolsTooSmallForTheirQueuesAreRefused) {
  const ServiceConfig cfg = config({"capacity.camera_queue=8", "capacity.stereo_frame_pool=6"});
  auto backend = open_backend(cfg);
  std::atomic<bool> stop{false};
  try {
    run_service(cfg, *backend, out("refused").string(), stop);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("capacity.stereo_frame_pool"), std::string::npos) << e.what();
  }
}

TEST_F(ServiceRun, RealTimeModePacesByTheWallClock) {
  const auto t0 = std::chrono::steady_clock::now();
  const RunReport r = run(config({"loop.mode=realtime", "replay.playback_speed=10"}), out("rt"));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double data_s = to_seconds(r.acquisition.last_stamp - r.acquisition.first_stamp);
  EXPECT_TRUE(r.acquisition.input_ended);
  EXPECT_GE(wall, 0.9 * data_s / 10.0);  // paced, not as fast as possible
  EXPECT_EQ(r.acquisition.sensors[0].samples, static_cast<std::uint64_t>(kFrames));
}

TEST_F(ServiceRun, StopRequestEndsTheRunWithOutputsFlushed) {
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.store(true);
  });
  const RunReport r = run(config({"loop.mode=realtime"}), out("stop"), stop);  // 1x: ~2 s of data
  stopper.join();
  EXPECT_TRUE(r.stopped_by_request);
  EXPECT_FALSE(r.acquisition.input_ended);
  EXPECT_TRUE(r.drained);
  const est::Trajectory gt = read_tum_trajectory((out("stop") / "groundtruth.tum").string());
  EXPECT_GT(gt.size(), 0u);
  EXPECT_LT(gt.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(gt.size(), r.acquisition.sensors[3].samples);  // every pose read was written
}

TEST_F(ServiceRun, RunsWithTheCameraAlone) {
  const RunReport r = run(config({"sensors.lidar.enabled=false"}), out("camera_only"));
  EXPECT_EQ(r.acquisition.sensors[1].samples, 0u);
  EXPECT_EQ(activations(r, "visual_odometry"), static_cast<std::uint64_t>(kFrames));
  EXPECT_TRUE(r.acquisition.input_ended);
}

TEST_F(ServiceRun, MaxDurationEndsTheRunEarly) {
  const RunReport r = run(config({"loop.max_duration_s=0.5"}), out("short"));
  EXPECT_FALSE(r.acquisition.input_ended);
  EXPECT_LE(r.acquisition.sensors[0].samples, 7u);
  EXPECT_GE(r.acquisition.sensors[0].samples, 5u);
}

TEST_F(ServiceRun, ACorruptScanIsReportedAndTheRunGoesOn) {
  const fs::path seq = *root_ / "seq_corrupt";
  fs::copy(*root_ / "seq", seq, fs::copy_options::recursive);
  const fs::path bad = seq / "velodyne" / "000005.bin";
  fs::resize_file(bad, fs::file_size(bad) - 3);
  const RunReport r = run(config({"replay.sequence_dir=" + seq.string()}), out("corrupt"));
  EXPECT_EQ(r.acquisition.sensors[1].read_errors, 1u);
  EXPECT_EQ(r.acquisition.sensors[1].samples, static_cast<std::uint64_t>(kFrames - 1));
  const std::string health = read_file(out("corrupt") / "health.csv");
  EXPECT_NE(health.find("000005.bin"), std::string::npos) << health;
  EXPECT_NE(health.find("lidar,error"), std::string::npos) << health;
  EXPECT_NE(health.find("lidar,ok,\"recovered\""), std::string::npos) << health;
}

}  // namespace
}  // namespace deckloc::app

namespace deckloc::app {
namespace {

// The demo config replays the generator's sequence; its mounts must be the generator's, or the
// replayed ground truth would be in the wrong body frame.
TEST(ServiceDemoConfig, MountsMatchTheSyntheticGenerator) {
  const ServiceConfig cfg = load_config(std::string(DECKLOC_SOURCE_DIR) + "/config/synthetic.yaml",
                                        {"replay.sequence_dir=/unused"});
  const sim::SyntheticRig rig = sim::synthetic_rig(sim::SyntheticSequenceOptions{});
  const Eigen::Isometry3d cam = sim::isometry_from_pose(to_pose(cfg.sensors.camera.T_body_camera));
  const Eigen::Isometry3d lidar = sim::isometry_from_pose(to_pose(cfg.sensors.lidar.T_body_lidar));
  EXPECT_TRUE(cam.isApprox(rig.T_body_camera, 1e-9)) << cam.matrix() << "\nvs\n" << rig.T_body_camera.matrix();
  EXPECT_TRUE(lidar.isApprox(rig.T_body_lidar, 1e-9)) << lidar.matrix();
}

}  // namespace
}  // namespace deckloc::app
