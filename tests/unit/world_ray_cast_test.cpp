// Rays cast into the repo's carrier deck hit paint, non-skid deck, the island and the sea where
// the geometry says they must, at exact ranges, and give the same answers from several threads.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {
namespace {

const std::string kBusyScene = std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml";
constexpr double kMaxRangeM = 130.0;  // the paper's lidar range
constexpr double kRangeTolerance = 1e-6;
const Eigen::Vector3d kDown = -Eigen::Vector3d::UnitZ();

class WorldRayCast : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = DeckWorld::load(kBusyScene).release(); }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }
  const SurfaceMaterial& material_of(const RayHit& hit) const { return world_->materials().at(hit.material); }

  static DeckWorld* world_;
  SeaSurface sea_;
};
DeckWorld* WorldRayCast::world_ = nullptr;

TEST_F(WorldRayCast, StraightDownOnTheCentreLineHitsWhitePaintAtOriginHeight) {
  RayHit hit;
  ASSERT_TRUE(world_->cast({50.0, 0.0, 10.0}, kDown, kMaxRangeM, sea_, hit));
  EXPECT_EQ(material_of(hit).name, "paint_white");
  EXPECT_EQ(material_of(hit).kind, SurfaceKind::kPaint);
  EXPECT_NEAR(hit.range_m, 10.0, kRangeTolerance);
  EXPECT_EQ(hit.object, kNoObject);
  EXPECT_TRUE(hit.normal_D.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(hit.surface_uv_m.isApprox(Eigen::Vector2d(50.0, 0.0)));
}

TEST_F(WorldRayCast, StraightDownOnOpenDeckHitsNonSkid) {
  RayHit hit;
  ASSERT_TRUE(world_->cast({-50.0, -10.0, 3.0}, kDown, kMaxRangeM, sea_, hit));
  EXPECT_EQ(material_of(hit).name, "non_skid");
  EXPECT_EQ(material_of(hit).kind, SurfaceKind::kDeck);
  EXPECT_NEAR(hit.range_m, 3.0, kRangeTolerance);
}

TEST_F(WorldRayCast, LinesOfOtherColoursAndTheHullNumberArePainted) {
  RayHit hit;
  ASSERT_TRUE(world_->cast({-100.0, -28.5, 5.0}, kDown, kMaxRangeM, sea_, hit));
  EXPECT_EQ(material_of(hit).name, "paint_yellow");
  ASSERT_TRUE(world_->cast({140.0, 5.0, 5.0}, kDown, kMaxRangeM, sea_, hit));  // middle bar of the 8
  EXPECT_EQ(material_of(hit).name, "paint_white");
  ASSERT_TRUE(world_->cast({142.5, 5.0, 5.0}, kDown, kMaxRangeM, sea_, hit));  // inside the 8's loop
  EXPECT_EQ(material_of(hit).name, "non_skid");
}

TEST_F(WorldRayCast, HorizontalRayHitsTheIslandAtTheGeometricDistance) {
  const Eigen::Vector3d origin(22.123, -10.0, 5.0);
  const Eigen::Vector3d direction = Eigen::Vector3d(0.1, -1.0, 0.0).normalized();
  RayHit hit;
  ASSERT_TRUE(world_->cast(origin, direction, kMaxRangeM, sea_, hit));
  ASSERT_NE(hit.object, kNoObject);
  const WorldObject& island = world_->objects().at(hit.object);
  EXPECT_EQ(island.name, "island");
  EXPECT_EQ(island.kind, SurfaceKind::kStructure);
  EXPECT_EQ(material_of(hit).name, "island_metal");
  // The island's inboard wall is the plane y = island.max_D.y().
  const double expected = (island.max_D.y() - origin.y()) / direction.y();
  EXPECT_NEAR(hit.range_m, expected, kRangeTolerance);
  EXPECT_TRUE(hit.normal_D.isApprox(Eigen::Vector3d::UnitY()));
  // The wall's uv runs along it (x) and up (z).
  EXPECT_NEAR(hit.surface_uv_m.x(), hit.point_D.x(), kRangeTolerance);
  EXPECT_NEAR(hit.surface_uv_m.y(), origin.z(), kRangeTolerance);
}

TEST_F(WorldRayCast, RayOverTheDeckEdgeHitsTheMovingSea) {
  const Eigen::Vector3d origin(-60.0, -28.0, 3.0);
  const Eigen::Vector3d direction = Eigen::Vector3d(0.0, -1.0, -0.5).normalized();
  RayHit at_start;
  ASSERT_TRUE(world_->cast(origin, direction, kMaxRangeM, sea_, at_start));
  EXPECT_EQ(material_of(at_start).kind, SurfaceKind::kSea);
  EXPECT_EQ(at_start.object, kNoObject);
  const double expected = (origin.z() + sea_.offset_m) / -direction.z();  // sea plane z = -18
  EXPECT_NEAR(at_start.range_m, expected, kRangeTolerance);
  EXPECT_NEAR(at_start.point_D.z(), -sea_.offset_m, kRangeTolerance);

  SeaSurface later = sea_;
  later.time_s = sea_.time_s + 1.0;
  RayHit one_second_later;
  ASSERT_TRUE(world_->cast(origin, direction, kMaxRangeM, later, one_second_later));
  EXPECT_NEAR(one_second_later.range_m, at_start.range_m, kRangeTolerance);
  EXPECT_TRUE((at_start.surface_uv_m - one_second_later.surface_uv_m).isApprox(sea_.flow_D * 1.0));
}

TEST_F(WorldRayCast, SeaBeyondMaxRangeAndRaysUpwardHitNothing) {
  RayHit hit;
  EXPECT_FALSE(world_->cast({-50.0, -10.0, 3.0}, Eigen::Vector3d::UnitZ(), kMaxRangeM, sea_, hit));
  const Eigen::Vector3d outward = Eigen::Vector3d(0.0, -1.0, -0.5).normalized();
  EXPECT_FALSE(world_->cast({-60.0, -28.0, 3.0}, outward, 40.0, sea_, hit));  // sea at ~47 m
}

TEST_F(WorldRayCast, DeckHidesTheSeaBelowIt) {
  RayHit hit;
  ASSERT_TRUE(world_->cast({-50.0, -10.0, 3.0}, kDown, kMaxRangeM, sea_, hit));
  EXPECT_NE(material_of(hit).kind, SurfaceKind::kSea);
}

// A lidar-like fan: 32 beams from -14 to +18 deg elevation, 1 deg azimuth steps.
std::vector<Eigen::Vector3d> lidar_directions() {
  constexpr int kBeams = 32;
  constexpr int kColumns = 360;
  constexpr double kMinElevationDeg = -14.0;
  constexpr double kElevationStepDeg = 32.0 / (kBeams - 1);
  std::vector<Eigen::Vector3d> out;
  for (int column = 0; column < kColumns; ++column) {
    for (int beam = 0; beam < kBeams; ++beam) {
      const double azimuth = column * M_PI / 180.0;
      const double elevation = (kMinElevationDeg + beam * kElevationStepDeg) * M_PI / 180.0;
      out.emplace_back(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                       std::sin(elevation));
    }
  }
  return out;
}

// Near the starboard edge, so the lowest beams clear the deck and reach the sea.
const Eigen::Vector3d kLidarOrigin(-40.0, -20.0, 3.0);

struct CastResult {
  bool hit = false;
  RayHit ray;
  bool operator==(const CastResult& o) const {
    return hit == o.hit && (!hit || (ray.range_m == o.ray.range_m && ray.material == o.ray.material &&
                                     ray.object == o.ray.object && ray.point_D == o.ray.point_D &&
                                     ray.normal_D == o.ray.normal_D && ray.surface_uv_m == o.ray.surface_uv_m));
  }
};

std::vector<CastResult> cast_all(const DeckWorld& world, const std::vector<Eigen::Vector3d>& directions,
                                 const SeaSurface& sea) {
  std::vector<CastResult> out(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    out[i].hit = world.cast(kLidarOrigin, directions[i], kMaxRangeM, sea, out[i].ray);
  }
  return out;
}

TEST_F(WorldRayCast, ConcurrentCastsFromTwoThreadsMatchSerialOnes) {
  const std::vector<Eigen::Vector3d> directions = lidar_directions();
  const std::vector<CastResult> serial = cast_all(*world_, directions, sea_);
  std::vector<CastResult> first;
  std::vector<CastResult> second;
  std::thread a([&] { first = cast_all(*world_, directions, sea_); });
  std::thread b([&] { second = cast_all(*world_, directions, sea_); });
  a.join();
  b.join();
  EXPECT_TRUE(first == serial);
  EXPECT_TRUE(second == serial);
  std::size_t kinds[7] = {};
  for (const CastResult& r : serial) {
    if (r.hit) ++kinds[static_cast<int>(world_->materials()[r.ray.material].kind)];
  }
  // The scan sees deck, paint, the island, objects, crew, aircraft and the sea.
  for (int kind = 0; kind < 7; ++kind) EXPECT_GT(kinds[kind], 0u) << "kind " << kind;
}

// Not a pass/fail criterion: prints single-core throughput for the sensor budget.
TEST_F(WorldRayCast, ReportsCastsPerSecondOnOneCore) {
  constexpr int kSweeps = 20;
  const std::vector<Eigen::Vector3d> directions = lidar_directions();
  std::size_t hits = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    RayHit hit;
    for (const Eigen::Vector3d& d : directions) hits += world_->cast(kLidarOrigin, d, kMaxRangeM, sea_, hit) ? 1 : 0;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double rate = static_cast<double>(kSweeps * directions.size()) / seconds;
  std::cout << "[ WorldRayCast ] " << static_cast<long>(rate) << " casts/s on one core (" << hits
            << " hits of " << kSweeps * directions.size() << ")\n";
  RecordProperty("casts_per_second", static_cast<int>(rate));
  EXPECT_GT(hits, 0u);

  // Sky rays leave the BVH at once; beams below the horizon nearly all hit deck, objects or sea.
  std::vector<Eigen::Vector3d> downward;
  for (const Eigen::Vector3d& d : directions) {
    if (d.z() < 0.0) downward.push_back(d);
  }
  std::size_t down_hits = 0;
  const auto down_start = std::chrono::steady_clock::now();
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    RayHit hit;
    for (const Eigen::Vector3d& d : downward) down_hits += world_->cast(kLidarOrigin, d, kMaxRangeM, sea_, hit) ? 1 : 0;
  }
  const double down_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - down_start).count();
  std::cout << "[ WorldRayCast ] " << static_cast<long>(kSweeps * downward.size() / down_seconds)
            << " casts/s on one core for beams below the horizon (" << down_hits << " hits of "
            << kSweeps * downward.size() << ")\n";
}

}  // namespace
}  // namespace deckloc::sim
