#include "firmware_app/config/config_include.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

namespace deckloc::app {

namespace {

namespace fs = std::filesystem;

// The files being read, outermost first: canonical paths to detect a cycle whatever the spelling,
// and the paths as written to show it.
struct IncludeChain {
  std::vector<std::string> canonical;
  std::vector<std::string> shown;
};

std::string canonical_name(const std::string& path) {
  std::error_code ignored;  // an unresolvable path is still a usable, if weaker, identity
  const fs::path canonical = fs::weakly_canonical(path, ignored);
  return canonical.empty() ? path : canonical.string();
}

// The file's text, or nullopt with the reason it cannot be read.
std::optional<std::string> try_read_text(const std::string& path, std::string& reason) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) {
    reason = "no such file";
    return std::nullopt;
  }
  if (!fs::is_regular_file(status)) {
    reason = "not a regular file";
    return std::nullopt;
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  if (!file) {
    reason = "read failed";
    return std::nullopt;
  }
  return text.str();
}

// Looks up without the side effect of the non-const operator[] (which adds an undefined entry).
bool has_key(const YAML::Node& map, const char* key) { return map[key].IsDefined(); }

[[noreturn]] void throw_syntax_error(const std::string& source, const YAML::Exception& error) {
  std::string where = source;
  if (!error.mark.is_null()) {
    where +=
        ":" + std::to_string(error.mark.line + 1) + ":" + std::to_string(error.mark.column + 1);
  }
  throw ConfigError(where + ": YAML syntax error: " + error.msg);
}

// Exactly one document whose top level is a map; an empty document is an empty map.
YAML::Node parse_document(const std::string& yaml, const std::string& source) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& error) {
    throw_syntax_error(source, error);
  }
  if (documents.size() > 1) {
    throw_problem({{source, 0},
                   "",
                   "holds " + std::to_string(documents.size()) + " YAML documents",
                   std::nullopt,
                   "one"});
  }
  if (documents.empty() || documents.front().IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!documents.front().IsMap()) {
    throw_problem({{source, 0},
                   "",
                   "the top level must be a map of keys",
                   describe_value(documents.front()),
                   "key: value lines"});
  }
  return documents.front();
}

YAML::Node merge_nodes(const YAML::Node& base, const YAML::Node& overlay) {
  if (base.IsMap() && overlay.IsNull()) return YAML::Clone(base);
  if (!base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
  YAML::Node merged(YAML::NodeType::Map);
  for (const auto& entry : base) {
    const std::string key = entry.first.Scalar();
    const YAML::Node over = overlay[key];
    merged[key] = over.IsDefined() ? merge_nodes(entry.second, over) : YAML::Clone(entry.second);
  }
  for (const auto& entry : overlay) {
    const std::string key = entry.first.Scalar();
    if (!base[key].IsDefined()) merged[key] = YAML::Clone(entry.second);
  }
  return merged;
}

// Each path of the merged tree takes its origin from the overlay when the overlay wrote it, else
// from the base.
void pick_origins(const YAML::Node& merged, const std::string& key_path, const OriginMap& base,
                  const OriginMap& overlay, OriginMap& picked) {
  const auto from_overlay = overlay.find(key_path);
  const auto from_base = base.find(key_path);
  if (from_overlay != overlay.end()) {
    picked[key_path] = from_overlay->second;
  } else if (from_base != base.end()) {
    picked[key_path] = from_base->second;
  }
  if (merged.IsMap()) {
    for (const auto& entry : merged) {
      pick_origins(entry.second, child_key_path(key_path, entry.first.Scalar()), base, overlay,
                   picked);
    }
  } else if (merged.IsSequence()) {
    std::size_t index = 0;
    for (const auto& element : merged) {
      pick_origins(element, element_key_path(key_path, index++), base, overlay, picked);
    }
  }
}

ConfigTree merge_trees(const ConfigTree& base, const ConfigTree& overlay) {
  ConfigTree merged;
  merged.root = merge_nodes(base.root, overlay.root);
  pick_origins(merged.root, "", base.origins, overlay.origins, merged.origins);
  return merged;
}

std::string include_target(const ConfigTree& tree) {
  const YAML::Node include = tree.root[kIncludeKey];
  if (!include.IsScalar() || include.Scalar().empty()) {
    throw_problem({tree.origin_of(kIncludeKey), kIncludeKey, "expected the path of a YAML file",
                   describe_value(include), "a path relative to this file"});
  }
  return include.Scalar();
}

std::string resolve_include(const std::string& including_source, const std::string& target) {
  const fs::path target_path(target);
  if (target_path.is_absolute()) return target;
  return (fs::path(including_source).parent_path() / target_path).lexically_normal().string();
}

[[noreturn]] void throw_include_cycle(const ConfigTree& tree, const IncludeChain& chain,
                                      const std::string& target, const std::string& resolved) {
  std::string cycle;
  for (const std::string& file : chain.shown) cycle += file + " -> ";
  throw_problem({tree.origin_of(kIncludeKey), kIncludeKey, "include cycle " + cycle + resolved,
                 target, "a file not already being read"});
}

ConfigTree read_tree(const std::string& yaml, const std::string& source, IncludeChain& chain);

ConfigTree read_included_base(const ConfigTree& including, const std::string& source,
                              IncludeChain& chain) {
  const std::string target = include_target(including);
  const std::string resolved = resolve_include(source, target);
  const std::string identity = canonical_name(resolved);
  if (std::find(chain.canonical.begin(), chain.canonical.end(), identity) !=
      chain.canonical.end()) {
    throw_include_cycle(including, chain, target, resolved);
  }
  std::string reason;
  const std::optional<std::string> text = try_read_text(resolved, reason);
  if (!text) {
    throw_problem({including.origin_of(kIncludeKey), kIncludeKey,
                   "cannot read included file " + resolved + ": " + reason, target, ""});
  }
  chain.canonical.push_back(identity);
  chain.shown.push_back(resolved);
  ConfigTree base = read_tree(*text, resolved, chain);
  chain.canonical.pop_back();
  chain.shown.pop_back();
  return base;
}

ConfigTree read_tree(const std::string& yaml, const std::string& source, IncludeChain& chain) {
  ConfigTree own;
  own.root = parse_document(yaml, source);
  record_origins(own.root, "", source, LineNumbers::kFromDocument, own.origins);
  if (!has_key(own.root, kIncludeKey)) return own;
  const ConfigTree base = read_included_base(own, source, chain);
  own.root.remove(kIncludeKey);  // consumed here; the schema never sees it
  own.origins.erase(kIncludeKey);
  return merge_trees(base, own);
}

ConfigTree read_tree_from(const std::string& yaml, const std::string& source) {
  IncludeChain chain{{canonical_name(source)}, {source}};
  return read_tree(yaml, source, chain);
}

}  // namespace

ConfigTree read_config_tree_file(const std::string& path) {
  std::string reason;
  const std::optional<std::string> text = try_read_text(path, reason);
  if (!text) throw_problem({{path, 0}, "", "cannot read config file: " + reason, std::nullopt, ""});
  return read_tree_from(*text, path);
}

ConfigTree read_config_tree_text(const std::string& yaml, const std::string& source_name) {
  return read_tree_from(yaml, source_name);
}

}  // namespace deckloc::app
