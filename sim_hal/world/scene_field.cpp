#include "sim_hal/world/scene_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deckloc::sim::world {
namespace {

std::string line_prefix(const std::string& file, const YAML::Mark& mark) {
  // yaml-cpp marks are 0-based and -1 when the node has no position (e.g. built in code).
  return mark.line >= 0 ? file + ":" + std::to_string(mark.line + 1) : file;
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

}  // namespace

SceneField::SceneField(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

SceneField SceneField::load_file(const std::string& file) {
  try {
    return SceneField(YAML::LoadFile(file), file, "");
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(file + ": cannot read scene file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(line_prefix(file, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

bool SceneField::has(const std::string& key) const {
  const YAML::Node& node = node_;  // const access does not insert missing keys
  return node.IsMap() && node[key].IsDefined() && !node[key].IsNull();
}

SceneField SceneField::child(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with key '" + key + "'");
  if (!has(key)) {
    throw std::runtime_error(line_prefix(file_, node_.Mark()) + ": " + child_path(path_, key) +
                             ": missing key");
  }
  const YAML::Node& node = node_;
  return SceneField(node[key], file_, child_path(path_, key));
}

std::vector<SceneField> SceneField::items() const {
  if (!node_.IsSequence()) fail("expected a sequence");
  std::vector<SceneField> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::pair<std::string, SceneField>> SceneField::entries() const {
  if (!node_.IsMap()) fail("expected a map");
  std::vector<std::pair<std::string, SceneField>> out;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    out.emplace_back(key, SceneField(entry.second, file_, child_path(path_, key)));
  }
  return out;
}

void SceneField::allow_only(std::initializer_list<const char*> allowed) const {
  for (const auto& [key, field] : entries()) {
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&key = key](const char* name) { return key == name; });
    if (!known) field.fail("unknown key");
  }
}

std::string SceneField::text() const {
  if (!node_.IsScalar()) fail("expected a single value");
  return node_.Scalar();
}

double SceneField::number() const {
  double value = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, value) || !std::isfinite(value)) {
    fail("expected a finite number");
  }
  return value;
}

double SceneField::number_in(double min, double max) const {
  const double value = number();
  if (value < min || value > max) {
    fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return value;
}

double SceneField::positive() const {
  const double value = number();
  if (value <= 0.0) fail("must be > 0");
  return value;
}

Eigen::Vector3d SceneField::vector3() const {
  const std::vector<SceneField> elements = items();
  if (elements.size() != 3) fail("expected [x, y, z]");
  return {elements[0].number(), elements[1].number(), elements[2].number()};
}

Eigen::Vector3d SceneField::positive_vector3() const {
  const std::vector<SceneField> elements = items();
  if (elements.size() != 3) fail("expected three sizes [x, y, z]");
  return {elements[0].positive(), elements[1].positive(), elements[2].positive()};
}

Polygon2 SceneField::points2() const {
  Polygon2 points;
  for (const SceneField& point : items()) {
    const std::vector<SceneField> xy = point.items();
    if (xy.size() != 2) point.fail("expected a point [x, y]");
    points.emplace_back(xy[0].number(), xy[1].number());
  }
  return points;
}

std::string SceneField::location() const {
  return line_prefix(file_, node_.Mark()) + ": " + (path_.empty() ? "(top level)" : path_);
}

void SceneField::fail(const std::string& problem) const {
  std::string value;
  if (node_.IsScalar()) value = " = '" + node_.Scalar() + "'";
  throw std::runtime_error(location() + value + ": " + problem);
}

}  // namespace deckloc::sim::world
