// A recording of the simulator replays as the live simulator ran: `deckloc record` writes the
// KITTI layout (plus the per-point ring/time, imu.csv and the deck-frame ground truth), and the
// replay backend then delivers the same samples - images, scans with every point's ring and time
// offset, IMU and ground truth - so the service produces the same outputs from either.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "firmware_app/config/config_loader.hpp"
#include "firmware_app/service/backend_factory.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(DECKLOC_SOURCE_DIR) + "/config/scenarios/nominal.yaml";
// Three seconds at a tenth of the resolution: 90 frames, 30 scans, 300 IMU samples.
const std::vector<std::string> kShort = {"sim.duration_s=3", "sim.camera_scale=0.1"};

// deckloc's exit code, with what it wrote to stderr shown when it fails.
::testing::AssertionResult deckloc_succeeds(const std::string& args) {
  const test::CliResult r = test::run_deckloc(args);
  if (r.status == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "deckloc " << args << " exited " << r.status << ":\n"
                                       << r.err;
}

std::string set_args(const std::vector<std::string>& overrides) {
  std::string args;
  for (const std::string& o : overrides) args += " --set " + o;
  return args;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool same_points(const hal::LidarScan& a, const hal::LidarScan& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const hal::LidarPoint &p = a[i], &q = b[i];
    if (p.x != q.x || p.y != q.y || p.z != q.z || p.intensity != q.intensity ||
        p.time_offset_s != q.time_offset_s || p.ring != q.ring) {
      return false;
    }
  }
  return true;
}

class SimRecordReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(deckloc_succeeds("record --config " + kScenario + set_args(kShort) + " --out " +
                                 (dir_ / "data").string()));
  }
  std::vector<std::string> replay_overrides() const {
    std::vector<std::string> o = kShort;
    o.push_back("backend=replay");
    o.push_back("replay.sequence_dir=" + (dir_ / "data").string());
    return o;
  }
  test::TempDir dir_;
};

TEST_F(SimRecordReplay, TheReplayDeliversTheLiveSamplesExactly) {
  const ServiceConfig live_cfg = load_config(kScenario, kShort);
  const ServiceConfig replay_cfg = load_config(kScenario, replay_overrides());
  const std::unique_ptr<hal::Backend> live = open_backend(live_cfg);
  const std::unique_ptr<hal::Backend> replay = open_backend(replay_cfg);
  ASSERT_NE(replay->imu(), nullptr);
  ASSERT_NE(replay->ground_truth(), nullptr);
  EXPECT_EQ(replay->rig().lidar->beams, live->rig().lidar->beams);

  const std::size_t pixels = 4096 * 4096;
  hal::StereoFrame fa, fb;
  fa.left = fa.right = fb.left = fb.right = hal::ImageBuffer(pixels);
  int frames = 0;
  while (live->stereo_camera()->next_sample_time()) {
    ASSERT_EQ(replay->stereo_camera()->next_sample_time(), live->stereo_camera()->next_sample_time());
    ASSERT_EQ(live->stereo_camera()->read(fa), hal::ReadStatus::kOk);
    ASSERT_EQ(replay->stereo_camera()->read(fb), hal::ReadStatus::kOk) << replay->stereo_camera()->error();
    ASSERT_EQ(fa.stamp, fb.stamp);
    ASSERT_EQ(fa.left.width(), fb.left.width());
    ASSERT_EQ(fa.left.height(), fb.left.height());
    const std::size_t n = static_cast<std::size_t>(fa.left.width()) * fa.left.height();
    ASSERT_EQ(std::memcmp(fa.left.data(), fb.left.data(), n), 0) << "left image of frame " << frames;
    ASSERT_EQ(std::memcmp(fa.right.data(), fb.right.data(), n), 0) << "right image of frame " << frames;
    ++frames;
  }
  EXPECT_FALSE(replay->stereo_camera()->next_sample_time());

  hal::LidarScan sa, sb;
  sa.reserve(static_cast<std::size_t>(live_cfg.sensors.lidar.max_points));
  sb.reserve(static_cast<std::size_t>(live_cfg.sensors.lidar.max_points));
  int scans = 0;
  while (live->lidar()->next_sample_time()) {
    ASSERT_EQ(replay->lidar()->next_sample_time(), live->lidar()->next_sample_time());
    ASSERT_EQ(live->lidar()->read(sa), hal::ReadStatus::kOk);
    ASSERT_EQ(replay->lidar()->read(sb), hal::ReadStatus::kOk) << replay->lidar()->error();
    ASSERT_EQ(sa.stamp, sb.stamp);
    ASSERT_EQ(sa.sweep_duration, sb.sweep_duration);
    ASSERT_GT(sa.size(), 1000u);
    ASSERT_TRUE(same_points(sa, sb)) << "scan " << scans;
    ++scans;
  }
  EXPECT_FALSE(replay->lidar()->next_sample_time());

  int imu_samples = 0;
  while (live->imu()->next_sample_time()) {
    hal::ImuSample a, b;
    ASSERT_EQ(live->imu()->read(a), hal::ReadStatus::kOk);
    ASSERT_EQ(replay->imu()->read(b), hal::ReadStatus::kOk);
    ASSERT_EQ(a.stamp, b.stamp);
    ASSERT_EQ(a.specific_force, b.specific_force) << "IMU sample " << imu_samples;
    ASSERT_EQ(a.angular_rate, b.angular_rate) << "IMU sample " << imu_samples;
    ++imu_samples;
  }
  EXPECT_FALSE(replay->imu()->next_sample_time());

  int poses = 0;
  while (live->ground_truth()->next_sample_time()) {
    hal::PoseStamped a, b;
    ASSERT_EQ(live->ground_truth()->read(a), hal::ReadStatus::kOk);
    ASSERT_EQ(replay->ground_truth()->read(b), hal::ReadStatus::kOk);
    ASSERT_EQ(a.stamp, b.stamp);
    ASSERT_EQ(a.pose.translation, b.pose.translation) << "ground truth " << poses;
    ASSERT_EQ(a.pose.quaternion_xyzw, b.pose.quaternion_xyzw) << "ground truth " << poses;
    ++poses;
  }
  EXPECT_FALSE(replay->ground_truth()->next_sample_time());
  EXPECT_GE(frames, 90);
  EXPECT_GE(scans, 30);
  EXPECT_GE(imu_samples, 300);
  EXPECT_GE(poses, 300);
}

// Every output the service writes from the data (trajectories and health; not the wall-clock
// timing) is byte-identical between the live simulator and its recording.
TEST_F(SimRecordReplay, TheServiceWritesTheSameOutputsLiveAndFromTheRecording) {
  const fs::path live = dir_ / "live", replayed = dir_ / "replay";
  ASSERT_TRUE(
      deckloc_succeeds("run --config " + kScenario + set_args(kShort) + " --out " + live.string()));
  ASSERT_TRUE(deckloc_succeeds("run --config " + kScenario + set_args(replay_overrides()) +
                               " --out " + replayed.string()));
  std::vector<std::string> compared;
  for (const auto& e : fs::directory_iterator(live)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".tum" && name != "health.csv") continue;
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(replayed / name));
    EXPECT_EQ(read_file(e.path()), read_file(replayed / name));
    compared.push_back(name);
  }
  EXPECT_NE(std::find(compared.begin(), compared.end(), "groundtruth.tum"), compared.end());
  EXPECT_NE(std::find(compared.begin(), compared.end(), "health.csv"), compared.end());
  for (const auto& e : fs::directory_iterator(replayed)) {
    if (e.path().extension() == ".tum") {
      EXPECT_TRUE(fs::exists(live / e.path().filename())) << e.path();
    }
  }
}

}  // namespace
}  // namespace deckloc::app
