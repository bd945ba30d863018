#include "firmware_app/config/config_tree.hpp"

namespace deckloc::app {

namespace {

// Long values are cut here in messages: enough to recognise them, short enough for one line.
constexpr std::size_t kMaxShownValueChars = 60;
constexpr const char* kEllipsis = "...";

int line_of(const YAML::Node& node, LineNumbers lines) {
  if (lines == LineNumbers::kNone || node.Mark().is_null()) return 0;
  return node.Mark().line + 1;  // yaml-cpp counts from 0
}

std::string flow_text(const YAML::Node& node) {
  if (node.IsMap()) {
    std::string text;
    for (const auto& entry : node) {
      text += (text.empty() ? "" : ", ") + flow_text(entry.first) + ": " + flow_text(entry.second);
    }
    return "{" + text + "}";
  }
  if (node.IsSequence()) {
    std::string text;
    for (const auto& element : node) text += (text.empty() ? "" : ", ") + flow_text(element);
    return "[" + text + "]";
  }
  return node.IsScalar() ? node.Scalar() : std::string();
}

std::string on_one_line(const std::string& text) {
  std::string line;
  for (const char c : text) line += (c == '\n') ? std::string("\\n") : std::string(1, c);
  return line;
}

void record_map_entries(const YAML::Node& map, const std::string& key_path,
                        const std::string& source, LineNumbers lines, OriginMap& origins) {
  std::map<std::string, int> first_line_of_key;
  for (const auto& entry : map) {
    const int key_line = line_of(entry.first, lines);
    if (!entry.first.IsScalar()) {
      throw_problem({{source, key_line},
                     key_path,
                     "keys must be plain names",
                     describe_value(entry.first),
                     ""});
    }
    const std::string key = entry.first.Scalar();
    const std::string path = child_key_path(key_path, key);
    const auto [earlier, is_new] = first_line_of_key.emplace(key, key_line);
    if (!is_new) {
      throw_problem({{source, key_line},
                     path,
                     "duplicate key, first given on line " + std::to_string(earlier->second),
                     std::nullopt,
                     "each key once"});
    }
    record_origins(entry.second, path, source, lines, origins);
    origins[path].line = key_line;  // point at the key, where the reader looks for it
  }
}

}  // namespace

Origin ConfigTree::origin_of(const std::string& key_path) const {
  std::string path = key_path;
  while (true) {
    const auto found = origins.find(path);
    if (found != origins.end()) return found->second;
    if (path.empty()) return {};
    const auto parent_end = path.find_last_of(".[");
    path = (parent_end == std::string::npos) ? std::string() : path.substr(0, parent_end);
  }
}

std::string child_key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_key_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

void record_origins(const YAML::Node& node, const std::string& key_path, const std::string& source,
                    LineNumbers lines, OriginMap& origins) {
  // The root stands for the whole file; "file:1:" would point at an arbitrary first key.
  const LineNumbers own_line = key_path.empty() ? LineNumbers::kNone : lines;
  origins[key_path] = Origin{source, line_of(node, own_line)};
  if (node.IsMap()) {
    record_map_entries(node, key_path, source, lines, origins);
  } else if (node.IsSequence()) {
    std::size_t index = 0;
    for (const auto& element : node) {
      record_origins(element, element_key_path(key_path, index++), source, lines, origins);
    }
  }
}

void erase_origins_at_and_below(const std::string& key_path, OriginMap& origins) {
  const auto is_at_or_below = [&key_path](const std::string& path) {
    if (key_path.empty()) return true;
    if (path.compare(0, key_path.size(), key_path) != 0) return false;
    return path.size() == key_path.size() || path[key_path.size()] == '.' ||
           path[key_path.size()] == '[';
  };
  for (auto it = origins.begin(); it != origins.end();) {
    it = is_at_or_below(it->first) ? origins.erase(it) : std::next(it);
  }
}

std::string describe_value(const YAML::Node& node) {
  const std::string text = on_one_line(flow_text(node));
  if (text.size() <= kMaxShownValueChars) return text;
  return text.substr(0, kMaxShownValueChars) + kEllipsis;
}

}  // namespace deckloc::app
