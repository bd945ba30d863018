#include "sim_hal/world/scene_file_reader.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "sim_hal/world/material_table.hpp"
#include "sim_hal/world/scene_field.hpp"

namespace deckloc::sim::world {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;
// `extends` chains deeper than this are almost surely a file extending itself.
constexpr int kMaxExtendsDepth = 4;
// The material every sea hit reports; the sea itself is not in the file's geometry.
constexpr const char* kSeaMaterialName = "sea";

// Top-level keys after `extends` is applied, each remembering the file it came from.
using TopLevelFields = std::map<std::string, SceneField>;

TopLevelFields read_top_level(const std::string& file, int depth) {
  const SceneField root = SceneField::load_file(file);
  root.allow_only({"extends", "materials", "deck", "paint", "prototypes", "structures", "objects"});
  TopLevelFields fields;
  if (root.has("extends")) {
    const SceneField extends = root.child("extends");
    if (depth >= kMaxExtendsDepth) extends.fail("extends nested too deeply (does it extend itself?)");
    const std::filesystem::path base = std::filesystem::path(file).parent_path() / extends.text();
    fields = read_top_level(base.string(), depth + 1);
  }
  for (const auto& [key, field] : root.entries()) {
    if (key != "extends") fields.insert_or_assign(key, field);
  }
  return fields;
}

const SceneField& required(const TopLevelFields& fields, const std::string& key, const std::string& file) {
  const auto it = fields.find(key);
  if (it == fields.end()) throw std::runtime_error(file + ": " + key + ": missing key");
  return it->second;
}

Eigen::Matrix3d yaw_rotation(double yaw_deg) {
  return Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Polygon2 read_convex_polygon(const SceneField& field) {
  Polygon2 polygon = field.points2();
  if (!orient_convex_counter_clockwise(polygon)) {
    field.fail("must be a convex polygon with at least 3 corners and non-zero area");
  }
  return polygon;
}

DeckDescription read_deck(const SceneField& deck, const MaterialTable& materials) {
  deck.allow_only({"top_z_m", "thickness_m", "surface", "edge", "slabs"});
  DeckDescription out;
  out.top_z_m = deck.child("top_z_m").number();
  out.bottom_z_m = out.top_z_m - deck.child("thickness_m").positive();
  out.surface_material = materials.resolve(deck.child("surface"));
  out.edge_material = materials.resolve(deck.child("edge"));
  const SceneField slabs = deck.child("slabs");
  for (const SceneField& slab : slabs.items()) {
    slab.allow_only({"name", "outline"});
    out.slabs.push_back({slab.child("name").text(), read_convex_polygon(slab.child("outline"))});
  }
  if (out.slabs.empty()) slabs.fail("the deck needs at least one slab");
  return out;
}

// A mark is a filled convex `polygon` or a `line` (polyline) brushed with `width_m`.
void read_paint_mark(const SceneField& mark, const MaterialTable& materials, std::vector<PaintPatch>& out) {
  mark.allow_only({"name", "material", "width_m", "line", "polygon"});
  const std::uint16_t material = materials.resolve(mark.child("material"));
  if (mark.has("polygon")) {
    if (mark.has("line")) mark.child("line").fail("a mark is either a line or a polygon");
    out.push_back({material, read_convex_polygon(mark.child("polygon"))});
    return;
  }
  const SceneField line = mark.child("line");
  const double width_m = mark.child("width_m").positive();
  const Polygon2 points = line.points2();
  if (points.size() < 2) line.fail("a line needs at least two points");
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    if ((points[i + 1] - points[i]).norm() <= 0.0) line.items()[i + 1].fail("repeats the previous point");
    out.push_back({material, stroke_rectangle(points[i], points[i + 1], width_m)});
  }
}

// A box in its owner's frame: `center` [x, y, z], `size` [x, y, z] > 0, optional `yaw_deg`.
SolidPart read_part(const SceneField& part, const MaterialTable& materials) {
  part.allow_only({"material", "center", "size", "yaw_deg"});
  SolidPart out;
  out.material = materials.resolve(part.child("material"));
  out.box.center_D = part.child("center").vector3();
  out.box.half_extents_m = 0.5 * part.child("size").positive_vector3();
  out.box.axes_D = yaw_rotation(part.has("yaw_deg") ? part.child("yaw_deg").number() : 0.0);
  return out;
}

struct Prototype {
  SurfaceKind kind = SurfaceKind::kObject;
  std::vector<SolidPart> parts;  // in the prototype's own frame, z = 0 on the deck top
};

Prototype read_prototype(const SceneField& field, const MaterialTable& materials) {
  Prototype out;
  out.kind = read_surface_kind(field.child("kind"));
  const SceneField parts = field.child("parts");
  for (const SceneField& part : parts.items()) out.parts.push_back(read_part(part, materials));
  if (out.parts.empty()) parts.fail("a solid needs at least one part");
  return out;
}

using PrototypeTable = std::map<std::string, Prototype>;

PrototypeTable read_prototypes(const SceneField& prototypes, const MaterialTable& materials) {
  PrototypeTable out;
  for (const auto& [name, field] : prototypes.entries()) {
    field.allow_only({"kind", "parts"});
    out.emplace(name, read_prototype(field, materials));
  }
  return out;
}

// A solid either names a `prototype` or gives its own `kind` and `parts`; `at` [x, y, yaw_deg]
// places its frame on the deck top.
SolidDescription read_solid(const SceneField& field, const MaterialTable& materials,
                            const PrototypeTable& prototypes, double deck_top_z_m) {
  field.allow_only({"name", "prototype", "kind", "parts", "at"});
  Prototype shape;
  if (field.has("prototype")) {
    const SceneField prototype = field.child("prototype");
    if (field.has("parts")) field.child("parts").fail("a solid with a prototype takes its parts from it");
    const auto it = prototypes.find(prototype.text());
    if (it == prototypes.end()) prototype.fail("unknown prototype");
    shape = it->second;
  } else {
    shape = read_prototype(field, materials);
  }
  const std::vector<SceneField> at = field.child("at").items();
  if (at.size() != 3) field.child("at").fail("expected [x, y, yaw_deg]");
  const Eigen::Matrix3d R_D_solid = yaw_rotation(at[2].number());
  const Eigen::Vector3d t_D_solid(at[0].number(), at[1].number(), deck_top_z_m);

  SolidDescription out;
  out.name = field.child("name").text();
  out.kind = shape.kind;
  for (SolidPart part : shape.parts) {
    part.box.center_D = R_D_solid * part.box.center_D + t_D_solid;
    part.box.axes_D = R_D_solid * part.box.axes_D;
    out.parts.push_back(part);
  }
  return out;
}

void read_solids(const SceneField& list, const MaterialTable& materials, const PrototypeTable& prototypes,
                 double deck_top_z_m, std::set<std::string>& names, std::vector<SolidDescription>& out) {
  for (const SceneField& field : list.items()) {
    SolidDescription solid = read_solid(field, materials, prototypes, deck_top_z_m);
    if (!names.insert(solid.name).second) field.child("name").fail("duplicate solid name");
    out.push_back(std::move(solid));
  }
}

}  // namespace

SceneDescription read_scene_file(const std::string& scene_file) {
  const TopLevelFields fields = read_top_level(scene_file, 0);
  const SceneField& materials_field = required(fields, "materials", scene_file);
  const MaterialTable materials = MaterialTable::read(materials_field);

  SceneDescription scene;
  scene.materials = materials.all();
  const std::optional<std::uint16_t> sea = materials.find(kSeaMaterialName);
  if (!sea || scene.materials[*sea].kind != SurfaceKind::kSea) {
    materials_field.fail(std::string("needs a material named '") + kSeaMaterialName + "' of kind sea");
  }
  scene.sea_material = *sea;
  scene.deck = read_deck(required(fields, "deck", scene_file), materials);

  if (fields.count("paint") != 0) {
    for (const SceneField& mark : fields.at("paint").items()) read_paint_mark(mark, materials, scene.paint);
  }
  const PrototypeTable prototypes =
      fields.count("prototypes") != 0 ? read_prototypes(fields.at("prototypes"), materials) : PrototypeTable{};
  std::set<std::string> names;
  for (const char* list : {"structures", "objects"}) {
    if (fields.count(list) != 0) {
      read_solids(fields.at(list), materials, prototypes, scene.deck.top_z_m, names, scene.solids);
    }
  }
  return scene;
}

}  // namespace deckloc::sim::world
