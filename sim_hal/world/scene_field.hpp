#pragma once
// Validated access to one node of a scene file. Each field knows the file it came from and the
// key path that led to it ("objects[3].parts[0].size[2]"), so every error is one line naming
// file, line (from yaml-cpp's Mark when it has one), key path and offending value.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "sim_hal/world/convex_polygon.hpp"

namespace deckloc::sim::world {

class SceneField {
 public:
  SceneField(YAML::Node node, std::string file, std::string path);

  // Parses a whole file; unreadable files and YAML syntax errors throw naming the file.
  static SceneField load_file(const std::string& file);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool has(const std::string& key) const;
  SceneField child(const std::string& key) const;  // throws "missing key"
  std::vector<SceneField> items() const;          // elements of a sequence
  std::vector<std::pair<std::string, SceneField>> entries() const;  // a map, in file order
  // Rejects keys outside `allowed`, which catches typos that would otherwise become defaults.
  void allow_only(std::initializer_list<const char*> allowed) const;

  std::string text() const;
  double number() const;
  double number_in(double min, double max) const;  // inclusive
  double positive() const;                         // > 0
  Eigen::Vector3d vector3() const;
  Eigen::Vector3d positive_vector3() const;
  Polygon2 points2() const;  // [[x, y], ...]

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  std::string location() const;  // "file:line: path"

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace deckloc::sim::world
