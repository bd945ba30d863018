#pragma once
// Reading configuration text into a ConfigTree, following `include:`.
//
// A file may name one base file at its top level: `include: base.yaml`, a path relative to the
// including file's directory. The base is read first (following its own include), then the
// including file is laid over it: maps merge key by key, recursively; sequences and scalars
// replace the base's value whole (a thread table is never half-merged); an empty map (`loop:`
// with every key commented out) changes nothing. An include cycle, or an included file that cannot
// be read, is an error naming the file that includes it.
#include <string>

#include "firmware_app/config/config_tree.hpp"

namespace deckloc::app {

inline constexpr const char* kIncludeKey = "include";

// Throws ConfigError for unreadable files, YAML syntax errors (with file and line), documents that
// are not a map, duplicate keys, bad includes.
ConfigTree read_config_tree_file(const std::string& path);
// The same from text; an include in it is resolved against the directory of source_name (the
// current directory when source_name has none).
ConfigTree read_config_tree_text(const std::string& yaml, const std::string& source_name);

}  // namespace deckloc::app
