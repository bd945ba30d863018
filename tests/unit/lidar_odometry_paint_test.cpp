// Paint points: deck markings, bright in the lidar's intensity on a flat floor, are found on their
// stripes, are not invented from the floor's own texture, and constrain the motion that the flat
// floor alone leaves free.
#include <gtest/gtest.h>

#include <random>

#include "estimation/lidar_odometry/feature_extraction.hpp"
#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kLidarHeightM = 3.2;    // the simulator's nominal mount above the deck
constexpr float kFloorIntensity = 0.03f;  // non-skid seen at grazing incidence
constexpr float kPaintFactor = 6.0f;      // white paint over non-skid (the scene's reflectivities)
constexpr float kTextureSpread = 0.35f;   // the floor's wear pattern: +-35 % around its mean

// A painted stripe on the floor z = 0: the segment a-b, width_m wide.
struct Stripe {
  Eigen::Vector2d a, b;
  double width_m;
  double distance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = b - a;
    const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (a + s * d)).norm();
  }
};

// Centre line and two side lines along x; three cross bars along y (what fixes the along-deck
// position).
std::vector<Stripe> deck_markings() {
  return {{{-60, 0}, {60, 0}, 0.3},   {{-60, 9}, {60, 9}, 0.45},  {{-60, -12}, {60, -12}, 0.3},
          {{-12, -20}, {-12, 20}, 0.45}, {{6, -20}, {6, 20}, 0.45}, {{21, -20}, {21, 20}, 0.45}};
}

double distance_to_paint(const std::vector<Stripe>& stripes, const Eigen::Vector3d& w) {
  double d = std::numeric_limits<double>::infinity();
  for (const Stripe& s : stripes) d = std::min(d, s.distance(w.head<2>()) - 0.5 * s.width_m);
  return d;
}

// Gives each floor return the intensity of what it hit: a textured floor, paint on the stripes.
void paint(LidarSweep& sweep, const test::PoseAt& pose_at, const std::vector<Stripe>& stripes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> texture(1.0f - kTextureSpread, 1.0f + kTextureSpread);
  for (LidarPoint& p : sweep.points) {
    const Eigen::Vector3d w = pose_at(sweep.stamp_s + p.time_offset_s) * Eigen::Vector3d(p.x, p.y, p.z);
    const bool painted = std::abs(w.z()) < 1e-3 && distance_to_paint(stripes, w) <= 0.0;
    p.intensity = kFloorIntensity * texture(rng) * (painted ? kPaintFactor : 1.0f);
  }
}

TEST(LidarOdometryPaint, PaintPointsLieOnTheStripes) {
  const test::Scene floor;
  const std::vector<Stripe> stripes = deck_markings();
  const Eigen::Isometry3d T = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0.1);
  LidarSweep sweep = test::cast_sweep(floor, test::LidarModel{}, 0.0, test::static_pose(T));
  paint(sweep, test::static_pose(T), stripes, 1);
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);
  ASSERT_GE(f.paint_targets.size(), 40u);
  for (const Feature& p : f.paint_targets) {
    EXPECT_LE(distance_to_paint(stripes, T * p.p), 1e-3) << "a paint point off the paint";
    EXPECT_GE(p.contrast, FeatureConfig{}.paint_contrast);
  }
}

TEST(LidarOdometryPaint, TexturedFloorAloneGivesNoPaint) {
  const test::Scene floor;
  const Eigen::Isometry3d T = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0);
  LidarSweep sweep = test::cast_sweep(floor, test::LidarModel{}, 0.0, test::static_pose(T));
  paint(sweep, test::static_pose(T), {}, 2);
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);
  EXPECT_GT(f.planes.size(), 100u);
  EXPECT_TRUE(f.paint_targets.empty()) << f.paint_targets.size() << " paint points on bare floor";
}

// A flat painted floor, nothing standing on it: geometry fixes height, roll and pitch only. Taxiing
// away from a standstill (1 m/s^2 up to 2 m/s, turning at 1 degree/s) for 5 s, the paint must
// carry x, y and yaw.
TEST(LidarOdometryPaint, PaintCarriesTheMotionAFlatFloorLeavesFree) {
  const test::Scene floor;
  const std::vector<Stripe> stripes = deck_markings();
  const test::LidarModel model;
  const Eigen::Isometry3d T0 = test::pose_xyz_yaw(-8, 2, kLidarHeightM, 0);
  const test::PoseAt moving = [&](double t) {
    constexpr double kAccel = 1.0, kSpeed = 2.0, kYawRate = 0.0175;
    const double ramp = kSpeed / kAccel;
    const double s = t < ramp ? 0.5 * kAccel * t * t : 0.5 * kAccel * ramp * ramp + kSpeed * (t - ramp);
    return T0 * test::pose_xyz_yaw(s, 0.1 * s, 0, kYawRate * t);
  };
  constexpr int kSweeps = 50;
  const auto run = [&](double paint_contrast, HealthState& last_state) {
    LidarOdometryConfig config;
    config.max_points = 40000;
    config.max_rings = 64;
    config.features.paint_contrast = paint_contrast;
    LidarOdometry lo(config);
    Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
    for (int k = 0; k < kSweeps; ++k) {
      LidarSweep sweep = test::cast_sweep(floor, model, k * model.sweep_s, moving, 10 + k);
      paint(sweep, moving, stripes, 100 + k);
      const OdometryStep& step = lo.process(sweep);
      last = step.T_map_lidar;
      last_state = step.health.state;
    }
    const Eigen::Isometry3d truth = T0.inverse() * moving((kSweeps - 1) * model.sweep_s);
    return (truth.inverse() * last).translation().norm();
  };
  HealthState with_state = HealthState::kLost, without_state = HealthState::kOk;
  const double with = run(FeatureConfig{}.paint_contrast, with_state);
  const double without = run(0.0, without_state);
  EXPECT_LT(with, 0.05) << "paint did not carry the along-floor motion (8 m driven)";  // measured 0.7 cm
  EXPECT_EQ(with_state, HealthState::kOk);
  EXPECT_NE(without_state, HealthState::kOk) << "the bare floor should be reported degenerate";
  // Without paint, degenerate directions keep their prediction, which from a standing start is no
  // motion at all: the estimate stays behind by most of the distance driven.
  EXPECT_GT(without, 1.0);
}

}  // namespace
}  // namespace deckloc::est::lo
