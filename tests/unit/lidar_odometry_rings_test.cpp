// Rings recovered from elevation angles for scans without a ring field, any beam count.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimation/lidar_odometry/ring_recovery.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::vector<LidarPoint> points_at(const std::vector<double>& elevations_deg, std::vector<int>& truth,
                                  double spread_deg) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> az(-3.14159, 3.14159), range(2.0, 80.0), jitter(-spread_deg, spread_deg);
  std::vector<LidarPoint> pts;
  for (int n = 0; n < 20000; ++n) {
    const int ring = static_cast<int>(rng() % elevations_deg.size());
    const double el = (elevations_deg[static_cast<std::size_t>(ring)] + jitter(rng)) * kDegToRad;
    const double a = az(rng), r = range(rng);
    LidarPoint p;
    p.x = static_cast<float>(r * std::cos(el) * std::cos(a));
    p.y = static_cast<float>(r * std::cos(el) * std::sin(a));
    p.z = static_cast<float>(r * std::sin(el));
    pts.push_back(p);
    truth.push_back(ring);
  }
  return pts;
}

TEST(LidarOdometryRings, UniformThirtyTwoBeams) {
  std::vector<double> el;
  for (int r = 0; r < 32; ++r) el.push_back(-14.0 + 32.0 * r / 31);
  std::vector<int> truth;
  std::vector<LidarPoint> pts = points_at(el, truth, 0.03);
  RingRecovery recovery(RingRecoveryConfig{});
  EXPECT_EQ(recovery.assign(pts), 32);
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(pts[i].ring, truth[i]) << i;
}

TEST(LidarOdometryRings, SixtyFourBeamsWithUnevenSpacing) {
  // HDL-64-like: the upper block 1/3 degree apart, the lower block 1/2 degree apart.
  std::vector<double> el;
  for (int r = 0; r < 32; ++r) el.push_back(-24.8 + 0.5 * r);
  for (int r = 0; r < 32; ++r) el.push_back(-8.5 + r / 3.0);
  std::vector<int> truth;
  std::vector<LidarPoint> pts = points_at(el, truth, 0.04);
  RingRecoveryConfig config;
  config.beams = 64;
  RingRecovery recovery(config);
  EXPECT_EQ(recovery.assign(pts), 64);
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(pts[i].ring, truth[i]) << i;
}

TEST(LidarOdometryRings, MissingBeamsStillOrderTheRest) {
  // Beams that saw nothing (sky) are absent; the others keep their order.
  std::vector<double> el = {-10, -9, -8, -2, -1};
  std::vector<int> truth;
  std::vector<LidarPoint> pts = points_at(el, truth, 0.03);
  RingRecovery recovery(RingRecoveryConfig{});
  EXPECT_EQ(recovery.assign(pts), 5);
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(pts[i].ring, truth[i]);
}

}  // namespace
}  // namespace deckloc::est::lo
