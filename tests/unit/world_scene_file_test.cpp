// The scene files in config/scenes/ load into a DeckWorld, and broken scene files are rejected
// with one-line messages naming file, line, key path and value.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "sim_hal/world/deck_world.hpp"
#include "tests/unit/temp_dir.hpp"

namespace deckloc::sim {
namespace {

const std::string kBusyScene = std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml";
const std::string kClearedScene = std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck_cleared.yaml";

std::size_t count_kind(const DeckWorld& world, SurfaceKind kind) {
  std::size_t n = 0;
  for (const WorldObject& object : world.objects()) n += object.kind == kind ? 1 : 0;
  return n;
}

TEST(WorldSceneFile, BusyDeckLoadsWithRealDeckSizeAndEveryKindOfObject) {
  const std::unique_ptr<DeckWorld> world = DeckWorld::load(kBusyScene);
  const Eigen::AlignedBox2d deck = world->deck_outline();
  EXPECT_NEAR(deck.sizes().x(), 330.0, 10.0);
  EXPECT_NEAR(deck.sizes().y(), 77.0, 3.0);
  EXPECT_EQ(count_kind(*world, SurfaceKind::kStructure), 1u);  // the island
  EXPECT_GE(count_kind(*world, SurfaceKind::kAircraft), 4u);
  EXPECT_GE(count_kind(*world, SurfaceKind::kCrew), 4u);
  EXPECT_GE(count_kind(*world, SurfaceKind::kObject), 8u);
  EXPECT_EQ(world->objects().front().name, "island");
  EXPECT_GT(world->objects().front().max_D.z(), 20.0);  // a tall island
}

TEST(WorldSceneFile, ClearedDeckKeepsDeckAndIslandButHasFarFewerObjects) {
  const std::unique_ptr<DeckWorld> busy = DeckWorld::load(kBusyScene);
  const std::unique_ptr<DeckWorld> cleared = DeckWorld::load(kClearedScene);
  EXPECT_TRUE(cleared->deck_outline().isApprox(busy->deck_outline()));
  EXPECT_EQ(cleared->materials().size(), busy->materials().size());
  EXPECT_EQ(count_kind(*cleared, SurfaceKind::kAircraft), 0u);
  EXPECT_EQ(count_kind(*cleared, SurfaceKind::kStructure), 1u);
  EXPECT_LE(cleared->objects().size() * 5, busy->objects().size());
}

TEST(WorldSceneFile, PaintIsBrighterAndMoreReflectiveThanNonSkid) {
  const std::unique_ptr<DeckWorld> world = DeckWorld::load(kBusyScene);
  const SurfaceMaterial* non_skid = nullptr;
  for (const SurfaceMaterial& m : world->materials()) {
    if (m.kind == SurfaceKind::kDeck) non_skid = &m;
  }
  ASSERT_NE(non_skid, nullptr);
  int paints = 0;
  for (const SurfaceMaterial& m : world->materials()) {
    if (m.kind != SurfaceKind::kPaint) continue;
    ++paints;
    EXPECT_GT(m.albedo, non_skid->albedo) << m.name;
    EXPECT_GT(m.reflectivity, non_skid->reflectivity) << m.name;
  }
  EXPECT_GE(paints, 3);  // white, yellow, red
}

// The smallest valid scene; each bad-file test breaks one thing in it.
const std::string kMinimalScene = R"(materials:
  grey: {kind: deck, albedo: 0.15, reflectivity: 0.1}
  sea: {kind: sea, albedo: 0.08, reflectivity: 0.02}
deck:
  top_z_m: 0.0
  thickness_m: 1.0
  surface: grey
  edge: grey
  slabs:
    - {name: main, outline: [[0, 0], [10, 0], [10, 10], [0, 10]]}
objects:
  - name: box_1
    at: [5, 5, 0]
    kind: object
    parts:
      - {material: grey, center: [0, 0, 0.5], size: [1, 1, 1]}
)";

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  std::string out = text;
  return out.replace(at, from.size(), to);
}

// Loads `scene` from a file and returns the error message ("" when it loads).
std::string load_error(const test::TempDir& dir, const std::string& scene) {
  const std::string file = (dir / "scene.yaml").string();
  std::ofstream(file) << scene;
  try {
    DeckWorld::load(file);
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    EXPECT_NE(message.find(file), std::string::npos) << "names the file: " << message;
    return message;
  }
  return "";
}

TEST(WorldSceneFile, MinimalSceneLoads) {
  const test::TempDir dir;
  EXPECT_EQ(load_error(dir, kMinimalScene), "");
}

TEST(WorldSceneFile, UnknownMaterialNamesKeyLineAndValue) {
  const test::TempDir dir;
  const std::string message = load_error(dir, replaced(kMinimalScene, "surface: grey", "surface: plastic"));
  EXPECT_NE(message.find("scene.yaml:7: deck.surface = 'plastic': unknown material"), std::string::npos)
      << message;
}

TEST(WorldSceneFile, NegativeSizeNamesTheElement) {
  const test::TempDir dir;
  const std::string message = load_error(dir, replaced(kMinimalScene, "size: [1, 1, 1]", "size: [1, -1, 1]"));
  EXPECT_NE(message.find("objects[0].parts[0].size[1] = '-1': must be > 0"), std::string::npos) << message;
}

TEST(WorldSceneFile, MissingKeyNamesTheKeyPath) {
  const test::TempDir dir;
  const std::string message = load_error(dir, replaced(kMinimalScene, "  thickness_m: 1.0\n", ""));
  EXPECT_NE(message.find("deck.thickness_m: missing key"), std::string::npos) << message;
}

TEST(WorldSceneFile, OutOfRangeAlbedoNamesTheMaterial) {
  const test::TempDir dir;
  const std::string message = load_error(dir, replaced(kMinimalScene, "albedo: 0.15", "albedo: 1.5"));
  EXPECT_NE(message.find("scene.yaml:2: materials.grey.albedo = '1.5': must be in [0"), std::string::npos)
      << message;
}

TEST(WorldSceneFile, NonConvexOutlineAndTypoedKeysAreRejected) {
  const test::TempDir dir;
  const std::string concave =
      load_error(dir, replaced(kMinimalScene, "[10, 10], [0, 10]", "[10, 10], [5, 2], [0, 10]"));
  EXPECT_NE(concave.find("deck.slabs[0].outline: must be a convex polygon"), std::string::npos) << concave;
  const std::string typo = load_error(dir, kMinimalScene + "  - {name: b, at: [1, 1, 0], prototyp: x}\n");
  EXPECT_NE(typo.find("objects[1].prototyp = 'x': unknown key"), std::string::npos) << typo;
}

TEST(WorldSceneFile, SceneWithoutSeaMaterialIsRejected) {
  const test::TempDir dir;
  const std::string message = load_error(dir, replaced(kMinimalScene, "sea: {kind: sea", "water: {kind: sea"));
  EXPECT_NE(message.find("materials: needs a material named 'sea'"), std::string::npos) << message;
}

}  // namespace
}  // namespace deckloc::sim
