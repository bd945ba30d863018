#pragma once
// A configuration as a YAML tree (includes merged, --set applied) together with where every part
// of it was written. Merging loses which file a node came from, so the origin of each key path
// ("sensors.camera.rate_hz", "threads[2].priority") is kept beside the tree; messages then name
// the included file or the --set that actually holds the bad value.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <string>

#include "firmware_app/config/config_error.hpp"

namespace deckloc::app {

using OriginMap = std::map<std::string, Origin>;  // key path -> where it was written

struct ConfigTree {
  YAML::Node root;    // always a map
  OriginMap origins;  // "" is the root

  // The origin of key_path, or of its nearest ancestor that has one (a missing key is reported
  // where its parent map is).
  Origin origin_of(const std::string& key_path) const;
};

// "a.b" from "a" and "b"; "b" from "" and "b".
std::string child_key_path(const std::string& parent, const std::string& key);
// "a[2]" from "a" and 2.
std::string element_key_path(const std::string& parent, std::size_t index);

// How record_origins marks lines: from the document, or none (a --set value is its own document,
// whose line 1 would mislead).
enum class LineNumbers { kFromDocument, kNone };

// Records the origin of `node` (at key_path) and of everything below it. Rejects what key paths
// cannot name: keys that are not plain text, and duplicate keys (yaml-cpp keeps both copies, and
// which one a lookup finds is an accident).
void record_origins(const YAML::Node& node, const std::string& key_path, const std::string& source,
                    LineNumbers lines, OriginMap& origins);

// Forgets key_path and every path below it (before a value there is replaced).
void erase_origins_at_and_below(const std::string& key_path, OriginMap& origins);

// The value as written, on one line and shortened, for the "got '...'" part of messages.
std::string describe_value(const YAML::Node& node);

}  // namespace deckloc::app
