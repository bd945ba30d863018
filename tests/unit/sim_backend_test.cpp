// The simulator behind the HAL: deterministic per seed, refuses a colliding route by the
// object's name, delivers each stream at its rate, and its faults act on the streams.
#include <gtest/gtest.h>

#include <cstring>

#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::sim {
namespace {

constexpr double kScale = 0.1;  // 192 x 108 pixels: the geometry of the paper's camera, fast

SimScenario small_scenario() {
  SimScenario s = default_sim_scenario(std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml");
  s.trajectory.taxi.waypoints = {{Eigen::Vector2d(-120, 0), 2.0}, {Eigen::Vector2d(-100, 0), 0.0}};
  s.duration_s = 1.0;
  s.camera = s.camera.scaled(kScale);
  return s;
}

struct Buffers {
  hal::StereoFrame frame;
  hal::LidarScan scan;
  Buffers() {
    frame.left = hal::ImageBuffer(192 * 108);
    frame.right = hal::ImageBuffer(192 * 108);
    scan.reserve(32 * 360);
  }
};

bool same_image(const hal::ImageBuffer& a, const hal::ImageBuffer& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.width() * a.height())) == 0;
}

TEST(SimBackend, SameSeedGivesTheSameSamples) {
  auto a = SimBackend::open(small_scenario());
  auto b = SimBackend::open(small_scenario());
  Buffers ba, bb;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(a->stereo_camera()->read(ba.frame), hal::ReadStatus::kOk);
    ASSERT_EQ(b->stereo_camera()->read(bb.frame), hal::ReadStatus::kOk);
    EXPECT_TRUE(same_image(ba.frame.left, bb.frame.left));
    EXPECT_TRUE(same_image(ba.frame.right, bb.frame.right));
  }
  ASSERT_EQ(a->lidar()->read(ba.scan), hal::ReadStatus::kOk);
  ASSERT_EQ(b->lidar()->read(bb.scan), hal::ReadStatus::kOk);
  ASSERT_EQ(ba.scan.size(), bb.scan.size());
  EXPECT_GT(ba.scan.size(), 1000u);  // the deck around the aircraft returns
  for (std::size_t i = 0; i < ba.scan.size(); ++i) ASSERT_EQ(ba.scan[i].x, bb.scan[i].x);
  // A different seed changes the noise.
  SimScenario other = small_scenario();
  other.seed = 2;
  auto c = SimBackend::open(other);
  Buffers bc;
  ASSERT_EQ(c->stereo_camera()->read(bc.frame), hal::ReadStatus::kOk);
  a = SimBackend::open(small_scenario());
  ASSERT_EQ(a->stereo_camera()->read(ba.frame), hal::ReadStatus::kOk);
  EXPECT_FALSE(same_image(ba.frame.left, bc.frame.left));
}

TEST(SimBackend, ARouteThroughAnObjectIsRefusedByName) {
  SimScenario s = small_scenario();
  s.trajectory.taxi.waypoints = {{Eigen::Vector2d(-70, 10), 2.0}, {Eigen::Vector2d(-40, 10), 0.0}};
  s.duration_s = 0;  // the whole route
  try {
    SimBackend::open(s);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("crate_1"), std::string::npos) << e.what();
  }
}

// A scan is stamped at its sweep's start but can reach the service only when the sweep is over;
// a camera frame is available at its capture time.
TEST(SimBackend, AScanIsAvailableWhenItsSweepEnds) {
  auto sim = SimBackend::open(small_scenario());
  hal::Lidar& lidar = *sim->lidar();
  hal::LidarScan scan;
  scan.reserve(20000);
  int scans = 0;
  while (const std::optional<TimeNs> stamp = lidar.next_sample_time()) {
    ASSERT_EQ(lidar.next_available_time(), *stamp + 100 * kNsPerMillisecond);  // 10 Hz sweep
    ASSERT_EQ(lidar.read(scan), hal::ReadStatus::kOk);
    EXPECT_EQ(scan.stamp, *stamp);
    ++scans;
  }
  EXPECT_FALSE(lidar.next_available_time());
  EXPECT_GT(scans, 0);
  EXPECT_EQ(sim->stereo_camera()->next_available_time(), sim->stereo_camera()->next_sample_time());
}

TEST(SimBackend, StreamsComeAtTheirRatesUntilTheEnd) {
  auto sim = SimBackend::open(small_scenario());
  int imu = 0, gt = 0;
  hal::ImuSample s;
  double mean_up = 0;
  while (sim->imu()->next_sample_time()) {
    ASSERT_EQ(sim->imu()->read(s), hal::ReadStatus::kOk);
    EXPECT_EQ(s.stamp, imu * 10 * kNsPerMillisecond);
    mean_up += s.specific_force[2];
    ++imu;
  }
  mean_up /= imu;
  hal::PoseStamped p;
  while (sim->ground_truth()->next_sample_time()) {
    ASSERT_EQ(sim->ground_truth()->read(p), hal::ReadStatus::kOk);
    ++gt;
  }
  EXPECT_EQ(imu, 101);  // 0 .. 1.00 s at 100 Hz
  EXPECT_EQ(gt, 101);
  // At the end of the route the aircraft has moved along +x; ground truth says so.
  EXPECT_GT(isometry_from_pose(p.pose).translation().x(), -120.0);
  // On a level-ish deck the accelerometer reads +g upward on average; the airframe shake
  // (1-5 Hz, 1 cm) adds several m/s^2 at any one instant, so only the mean is this close.
  EXPECT_NEAR(mean_up, 9.81, 0.5);
}

TEST(SimBackend, WithoutShakeOrSeaTheImuReadsGravity) {
  SimScenario s = small_scenario();
  s.trajectory.shake.shake_scale = 0;
  s.trajectory.ship.sea = motion::calm_sea_state();
  auto sim = SimBackend::open(s);
  hal::ImuSample imu;  // t = 0: the taxi starts from rest
  ASSERT_EQ(sim->imu()->read(imu), hal::ReadStatus::kOk);
  EXPECT_NEAR(imu.specific_force[2], 9.80665, 0.05);
  EXPECT_NEAR(imu.angular_rate[2], 0.0, 0.01);
}

TEST(SimBackend, TheImuReadsInItsOwnAxesAtItsMount) {
  // Forward-right-down axes, 3 m ahead of the body origin and 1.2 m up. Both units draw the same
  // noise in their own axes, so readings agree through the axes only to the noise (0.02 m/s^2
  // and 0.002 rad/s per sample).
  const auto mounted = [](SimScenario s) {
    s.T_body_imu.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    s.T_body_imu.translation() = Eigen::Vector3d(3.0, 0.0, 1.2);
    return s;
  };
  const auto in_imu_axes = [](const double* v) { return Eigen::Vector3d(v[0], -v[1], -v[2]); };
  // At rest, without shake or sea, it reads gravity along its -z.
  SimScenario still = small_scenario();
  still.trajectory.shake.shake_scale = 0;
  still.trajectory.ship.sea = motion::calm_sea_state();
  hal::ImuSample a, b;
  ASSERT_EQ(SimBackend::open(mounted(still))->imu()->read(b), hal::ReadStatus::kOk);
  EXPECT_NEAR(b.specific_force[2], -9.80665, 0.1);
  // With the airframe's shake the body rotates: the rates agree through the axes, while the
  // forces differ by the lever arm's tangential and centripetal terms.
  auto origin = SimBackend::open(small_scenario());
  auto imu = SimBackend::open(mounted(small_scenario()));
  double max_force_difference = 0, max_rate_difference = 0;
  while (origin->imu()->next_sample_time()) {
    ASSERT_EQ(origin->imu()->read(a), hal::ReadStatus::kOk);
    ASSERT_EQ(imu->imu()->read(b), hal::ReadStatus::kOk);
    const Eigen::Vector3d rate_b(b.angular_rate[0], b.angular_rate[1], b.angular_rate[2]);
    const Eigen::Vector3d force_b(b.specific_force[0], b.specific_force[1], b.specific_force[2]);
    max_rate_difference = std::max(max_rate_difference, (in_imu_axes(a.angular_rate.data()) - rate_b).norm());
    max_force_difference = std::max(max_force_difference, (in_imu_axes(a.specific_force.data()) - force_b).norm());
  }
  EXPECT_LT(max_rate_difference, 0.02);
  EXPECT_GT(max_force_difference, 0.5);
}

TEST(SimBackend, CameraFreezeRepeatsTheLastFrameAndDropoutSilencesTheLidar) {
  SimScenario s = small_scenario();
  s.faults = {{SimFaultKind::kCameraFreeze, 0.2, 0.3, LightingCondition::kDay},
              {SimFaultKind::kLidarDropout, 0.3, 0.4, LightingCondition::kDay}};
  auto sim = SimBackend::open(s);
  Buffers b;
  hal::ImageBuffer before(192 * 108);
  int frozen = 0;
  while (sim->stereo_camera()->next_sample_time()) {
    ASSERT_EQ(sim->stereo_camera()->read(b.frame), hal::ReadStatus::kOk);
    const double t = to_seconds(b.frame.stamp);
    if (t < 0.2) {
      before.resize(b.frame.left.width(), b.frame.left.height());
      std::memcpy(before.data(), b.frame.left.data(), 192 * 108);
    } else if (t < 0.5) {
      EXPECT_TRUE(same_image(b.frame.left, before)) << "t " << t;
      ++frozen;
    } else {
      EXPECT_FALSE(same_image(b.frame.left, before)) << "t " << t;
    }
  }
  EXPECT_EQ(frozen, 9);  // 0.2 .. 0.467 at 30 Hz
  std::vector<double> scan_starts;
  while (sim->lidar()->next_sample_time()) {
    ASSERT_EQ(sim->lidar()->read(b.scan), hal::ReadStatus::kOk);
    scan_starts.push_back(to_seconds(b.scan.stamp));
  }
  for (double t : scan_starts) EXPECT_FALSE(t >= 0.3 - 1e-9 && t < 0.7 - 1e-9) << t;
  EXPECT_EQ(scan_starts.size(), 6u);  // sweeps at 0, .1, .2 and .7, .8, .9 (each ends by 1 s)
}

}  // namespace
}  // namespace deckloc::sim
