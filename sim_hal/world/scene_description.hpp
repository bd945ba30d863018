#pragma once
// A scene file's content once read and validated: plain data in the deck frame, material names
// already resolved to indices. EmbreeDeckWorld builds everything it casts against from this.
#include <cstdint>
#include <string>
#include <vector>

#include "sim_hal/world/convex_polygon.hpp"
#include "sim_hal/world/deck_world.hpp"
#include "sim_hal/world/oriented_box.hpp"

namespace deckloc::sim::world {

// One convex piece of the flight deck, extruded from the deck top down by the deck thickness.
struct DeckSlab {
  std::string name;
  Polygon2 outline_ccw;
};

struct DeckDescription {
  double top_z_m = 0.0;
  double bottom_z_m = -1.0;
  std::uint16_t surface_material = 0;  // top face wherever no paint is
  std::uint16_t edge_material = 0;     // side and bottom faces
  std::vector<DeckSlab> slabs;
};

// A convex patch of paint on the deck top (strokes are already turned into rectangles).
struct PaintPatch {
  std::uint16_t material = 0;
  Polygon2 outline_ccw;
};

struct SolidPart {
  std::uint16_t material = 0;
  OrientedBox box;
};

// A named solid on the deck: the island (a structure) or a movable object, made of boxes.
struct SolidDescription {
  std::string name;
  SurfaceKind kind = SurfaceKind::kObject;
  std::vector<SolidPart> parts;
};

struct SceneDescription {
  std::vector<SurfaceMaterial> materials;
  std::uint16_t sea_material = 0;
  DeckDescription deck;
  std::vector<PaintPatch> paint;       // later patches are painted over earlier ones
  std::vector<SolidDescription> solids;  // structures first, then objects
};

}  // namespace deckloc::sim::world
