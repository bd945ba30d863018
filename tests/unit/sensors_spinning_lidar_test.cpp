// The spinning lidar against the analytic FlatDeckWorld.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim_hal/sensors/spinning_lidar.hpp"
#include "sim_hal/sensors/test_support/flat_deck_world.hpp"

namespace deckloc::sim {
namespace {

using testing::FlatDeckWorld;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLidarHeightM = 3.0;

Eigen::Isometry3d level_at(const Eigen::Vector3d& p, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

LidarPoseAt standing_at(const Eigen::Vector3d& p) {
  return [p](double) { return level_at(p); };
}

hal::LidarScan make_scan(const SpinningLidarConfig& config) {
  hal::LidarScan scan;
  scan.reserve(config.max_points());
  return scan;
}

Eigen::Vector3d xyz(const hal::LidarPoint& p) { return {p.x, p.y, p.z}; }

TEST(SensorsSpinningLidar, DefaultsAreThePapersLidar) {
  const SpinningLidarConfig config;
  EXPECT_EQ(config.beams, 32);
  EXPECT_EQ(config.columns(), 360);
  EXPECT_NEAR(config.beam_elevation_rad(0), -14.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(config.beam_elevation_rad(31), 18.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(config.sweep_duration_s(), 0.1);
  // Clockwise from the rear: first column just clockwise of +-180, forward (0) at mid-sweep.
  EXPECT_NEAR(config.column_azimuth_rad(0), kPi - 0.5 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(config.column_azimuth_rad(180), -0.5 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(config.column_time_offset_s(359), 0.1 * 359.5 / 360.0, 1e-12);
}

TEST(SensorsSpinningLidar, RingsElevationsAndTimeOffsetsAreRight) {
  FlatDeckWorld world;
  const SpinningLidar lidar;
  const SpinningLidarConfig& c = lidar.config();
  hal::LidarScan scan = make_scan(c);
  lidar.scan(world, SeaSurface{}, 5.0, standing_at({0, 0, kLidarHeightM}), 1, scan);
  ASSERT_GT(scan.size(), 1000u);
  for (const hal::LidarPoint& p : scan) {
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y));
    EXPECT_NEAR(elevation, c.beam_elevation_rad(p.ring), 1e-5);
    // The head turns clockwise from the rear at a constant rate: the fire time follows from the
    // azimuth, whatever the sweep's firing phase (modulo the sweep, for a column at +-180).
    const double azimuth = std::atan2(p.y, p.x);
    const double from_azimuth_s = (kPi - azimuth) / (2.0 * kPi) * c.sweep_duration_s();
    EXPECT_NEAR(std::remainder(p.time_offset_s - from_azimuth_s, c.sweep_duration_s()), 0.0, 1e-6);
  }
  EXPECT_EQ(scan.stamp, from_seconds(5.0));
  EXPECT_EQ(scan.sweep_duration, from_seconds(0.1));
}

// The firing phase of a scan: where its columns fall within the azimuth step, in [0, 1).
std::vector<double> firing_phases(const hal::LidarScan& scan, int columns) {
  std::vector<double> phases;
  for (const hal::LidarPoint& p : scan) {
    const double steps = (kPi - std::atan2(p.y, p.x)) / (2.0 * kPi) * columns;
    phases.push_back(steps - std::floor(steps));
  }
  return phases;
}

double phase_of(const hal::LidarScan& scan, int columns) {
  const std::vector<double> phases = firing_phases(scan, columns);
  EXPECT_FALSE(phases.empty());
  // One phase per sweep (away from the wrap at 0 / 1, where float rounding may flip it).
  const bool away_from_wrap = !phases.empty() && phases.front() > 1e-3 && phases.front() < 1 - 1e-3;
  for (double phase : phases) {
    if (away_from_wrap) {
      EXPECT_NEAR(phase, phases.front(), 1e-4);
    }
  }
  return phases.empty() ? -1.0 : phases.front();
}

TEST(SensorsSpinningLidar, EverySweepFiresAtItsOwnPhase) {
  FlatDeckWorld world;
  const SpinningLidar lidar;
  const int columns = lidar.config().columns();
  hal::LidarScan scan = make_scan(lidar.config());
  std::vector<double> phases;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), seed, scan);
    phases.push_back(phase_of(scan, columns));
  }
  // The same seed fires at the same phase; the phases of many sweeps cover the step.
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 1, scan);
  EXPECT_DOUBLE_EQ(phase_of(scan, columns), phases.front());
  std::sort(phases.begin(), phases.end());
  EXPECT_LT(phases.front(), 0.1);
  EXPECT_GT(phases.back(), 0.9);
  for (std::size_t i = 1; i < phases.size(); ++i) EXPECT_LT(phases[i] - phases[i - 1], 0.25);

  // Without the draw every sweep fires mid-step, as column_azimuth_rad's default says.
  SpinningLidarConfig locked;
  locked.random_firing_phase = false;
  const SpinningLidar locked_lidar(locked);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    locked_lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), seed, scan);
    EXPECT_NEAR(phase_of(scan, columns), SpinningLidarConfig::kMidColumnPhase, 1e-4);
  }
}

TEST(SensorsSpinningLidar, DeckRangesMatchGeometryWithinNoise) {
  FlatDeckWorld world;
  const SpinningLidar lidar;
  const double sigma = lidar.config().range_noise_std_m;
  hal::LidarScan scan = make_scan(lidar.config());
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 2, scan);
  double sum = 0.0, sum_sq = 0.0, n = 0.0, within = 0.0;
  for (const hal::LidarPoint& p : scan) {
    const Eigen::Vector3d v = xyz(p);
    const double geometric = kLidarHeightM / (-v.normalized().z());  // to the plane z = 0
    const double error = v.norm() - geometric;
    sum += error;
    sum_sq += error * error;
    n += 1.0;
    within += std::abs(error) < 3.0 * sigma;
  }
  ASSERT_GT(n, 1000.0);
  EXPECT_NEAR(sum / n, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n), sigma, 0.1 * sigma);
  EXPECT_GT(within / n, 0.99);  // 99.7 % for a Gaussian
}

TEST(SensorsSpinningLidar, NoReturnsFromTheSky) {
  FlatDeckWorld world;  // nothing above the deck
  const SpinningLidar lidar;
  hal::LidarScan scan = make_scan(lidar.config());
  const LidarScanStats stats =
      lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 3, scan);
  for (const hal::LidarPoint& p : scan) EXPECT_LT(p.z, 0.0f);
  // Every beam at or above the horizon sees sky: 360 columns x the upward rings at least.
  int upward_rings = 0;
  for (int r = 0; r < lidar.config().beams; ++r) upward_rings += lidar.config().beam_elevation_rad(r) >= 0.0;
  EXPECT_GE(stats.no_hit, static_cast<std::size_t>(upward_rings * lidar.config().columns()));
  EXPECT_EQ(stats.points + stats.no_hit + stats.undetected + stats.dropped_full,
            lidar.config().max_points());
}

TEST(SensorsSpinningLidar, WaterReturnsAreWeakOrAbsent) {
  FlatDeckWorld world;
  const SpinningLidar lidar;
  hal::LidarScan scan = make_scan(lidar.config());
  // At the port deck edge: half the downward beams go over the edge to the sea 21 m below.
  const LidarScanStats stats =
      lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 39.5, kLidarHeightM}), 4, scan);
  std::size_t sea_points = 0;
  for (const hal::LidarPoint& p : scan) sea_points += p.z < -10.0f;  // below the deck
  EXPECT_GT(stats.undetected, 1000u);
  EXPECT_LT(sea_points, stats.undetected / 20);
}

TEST(SensorsSpinningLidar, PaintIsBrighterThanPlainDeck) {
  FlatDeckWorld world;
  world.markers.push_back({{10.0, 0.0}, 6.0, 0.0});  // a 12 m painted square ahead: rings 0..3
  const SpinningLidar lidar;
  hal::LidarScan scan = make_scan(lidar.config());
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 5, scan);
  // Compare within each ring (same range and incidence on a flat deck).
  std::vector<double> paint_sum(32), paint_n(32), deck_sum(32), deck_n(32);
  for (const hal::LidarPoint& p : scan) {
    const bool on_paint = world.paint_at(xyz(p) + Eigen::Vector3d(0, 0, kLidarHeightM));
    (on_paint ? paint_sum : deck_sum)[p.ring] += p.intensity;
    (on_paint ? paint_n : deck_n)[p.ring] += 1;
    EXPECT_GE(p.intensity, 0.0f);
    EXPECT_LE(p.intensity, 1.0f);
    EXPECT_FLOAT_EQ(p.intensity * 255.0f, std::round(p.intensity * 255.0f));  // 8-bit levels
  }
  int compared = 0;
  for (int r = 0; r < 32; ++r) {
    if (paint_n[r] == 0 || deck_n[r] == 0) continue;
    EXPECT_GT(paint_sum[r] / paint_n[r], deck_sum[r] / deck_n[r]) << "ring " << r;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

// Given the camera's textures, the deck's lidar intensity carries the albedo's pattern (what the
// mutual-information calibration correlates): within a ring (same range and incidence) it varies
// from column to column, and it averages to what the untextured material gives.
TEST(SensorsSpinningLidar, TexturedReflectivityFollowsTheAlbedoPatternAndKeepsItsMean) {
  constexpr double kMinRelativeSpread = 0.1;
  const FlatDeckWorld world;
  MaterialTextures textures;
  textures.update(world.materials());
  const SpinningLidar lidar;
  hal::LidarScan plain = make_scan(lidar.config()), textured = make_scan(lidar.config());
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 6, plain);
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 6, textured, &textures);
  // Per ring: the spread of intensity across columns, and the mean, for both scans.
  std::vector<double> sum_p(32), sum_t(32), sq_t(32), sq_p(32), n_p(32), n_t(32);
  for (const hal::LidarPoint& p : plain) {
    sum_p[p.ring] += p.intensity;
    sq_p[p.ring] += p.intensity * p.intensity;
    n_p[p.ring] += 1;
  }
  for (const hal::LidarPoint& p : textured) {
    sum_t[p.ring] += p.intensity;
    sq_t[p.ring] += p.intensity * p.intensity;
    n_t[p.ring] += 1;
  }
  int compared = 0;
  for (int r = 0; r < 32; ++r) {
    if (n_p[r] < 100 || n_t[r] < 100) continue;  // rings that see the deck all around
    const double mean_p = sum_p[r] / n_p[r], mean_t = sum_t[r] / n_t[r];
    const double sd_p = std::sqrt(std::max(0.0, sq_p[r] / n_p[r] - mean_p * mean_p));
    const double sd_t = std::sqrt(std::max(0.0, sq_t[r] / n_t[r] - mean_t * mean_t));
    // The deck's wear swings its albedo by tens of per cent at the beam's scale; without
    // textures only range and incidence vary within a ring (a few per cent).
    EXPECT_GT(sd_t, kMinRelativeSpread * mean_t) << "ring " << r << ": the pattern shows in the intensity";
    EXPECT_GT(sd_t, 3.0 * sd_p) << "ring " << r;
    EXPECT_NEAR(mean_t, mean_p, 0.25 * mean_p) << "ring " << r << ": the pattern averages to the material's";
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

// A moving lidar fires each column from where it is at that instant: put each point back into D
// with the pose at its own time and it lies on the true surface; use the sweep-start pose for all
// (no deskew) and it does not.
TEST(SensorsSpinningLidar, MotionDistortsTheScanByExactlyTheMotion) {
  FlatDeckWorld world;
  world.add_box("wall", {20.0, -30.0, 0.0}, {21.0, 30.0, 10.0});
  const SpinningLidar lidar;
  const double speed = 8.0, yaw_rate = 0.8, start = 2.0;  // m/s, rad/s, s
  const LidarPoseAt pose_at = [&](double t) {
    return level_at({speed * (t - start), 0.0, kLidarHeightM}, yaw_rate * (t - start));
  };
  hal::LidarScan scan = make_scan(lidar.config());
  lidar.scan(world, SeaSurface{}, start, pose_at, 6, scan);
  const double tolerance = 5.0 * lidar.config().range_noise_std_m;
  double worst_deskewed = 0.0, worst_skewed = 0.0;
  for (const hal::LidarPoint& p : scan) {
    const Eigen::Vector3d v = xyz(p);
    auto residual = [&](const Eigen::Isometry3d& T) {  // measured range vs range to the surface
      RayHit hit;
      const Eigen::Vector3d dir = T.linear() * v.normalized();
      if (!world.cast(T.translation(), dir, 1e3, SeaSurface{}, hit)) return 1e3;
      return std::abs(hit.range_m - v.norm());
    };
    worst_deskewed = std::max(worst_deskewed, residual(pose_at(start + p.time_offset_s)));
    worst_skewed = std::max(worst_skewed, residual(pose_at(start)));
  }
  EXPECT_LT(worst_deskewed, tolerance);
  EXPECT_GT(worst_skewed, 0.5);
}

TEST(SensorsSpinningLidar, SameSeedSameScan) {
  FlatDeckWorld world;
  world.add_box("crate", {6.0, -1.0, 0.0}, {8.0, 1.0, 2.0});
  const SpinningLidar lidar;
  hal::LidarScan a = make_scan(lidar.config()), b = make_scan(lidar.config());
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 9, a);
  lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 9, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].intensity, b[i].intensity);
  }
}

TEST(SensorsSpinningLidar, FullScanCountsWhatItDrops) {
  FlatDeckWorld world;
  const SpinningLidar lidar;
  hal::LidarScan scan;
  scan.reserve(100);
  const LidarScanStats stats =
      lidar.scan(world, SeaSurface{}, 0.0, standing_at({0, 0, kLidarHeightM}), 1, scan);
  EXPECT_EQ(scan.size(), 100u);
  EXPECT_EQ(stats.points, 100u);
  EXPECT_GT(stats.dropped_full, 1000u);
  EXPECT_EQ(scan.capacity(), 100u);
}

}  // namespace
}  // namespace deckloc::sim
