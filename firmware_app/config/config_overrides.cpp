#include "firmware_app/config/config_overrides.hpp"

#include <cctype>
#include <charconv>
#include <cstddef>
#include <optional>

#include "firmware_app/config/config_include.hpp"

namespace deckloc::app {

namespace {

constexpr const char* kOverrideForm = "key.path=value";
constexpr const char* kKeyPathForm =
    "keys separated by '.', [N] for a table entry, e.g. "
    "threads[2].priority";

// One step of a key path: a map key, or an index into a sequence.
struct PathStep {
  std::string key;                   // empty for an index step
  std::optional<std::size_t> index;  // set for an index step
  std::string path;                  // the key path up to and including this step
};

struct Override {
  std::string text;  // as given, for messages
  std::vector<PathStep> steps;
  YAML::Node value;
};

[[noreturn]] void reject(const std::string& key_path, const std::string& problem,
                         const std::string& got, const std::string& allowed) {
  throw_problem({{kOverrideSource, 0}, key_path, problem, got, allowed});
}

bool is_key_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Reads "[N]" at text[pos]; advances pos past it.
std::size_t parse_index(const std::string& text, std::size_t& pos) {
  const std::size_t digits_begin = ++pos;
  while (pos < text.size() && is_digit(text[pos])) ++pos;
  if (pos == digits_begin || pos >= text.size() || text[pos] != ']') {
    reject("", "bad key path", text, kKeyPathForm);
  }
  std::size_t index = 0;
  const auto parsed = std::from_chars(text.data() + digits_begin, text.data() + pos, index);
  if (parsed.ec != std::errc()) reject("", "bad key path: index too large", text, kKeyPathForm);
  ++pos;
  return index;
}

// Reads a key at text[pos]; advances pos past it.
std::string parse_key(const std::string& text, std::size_t& pos) {
  const std::size_t begin = pos;
  while (pos < text.size() && is_key_char(text[pos])) ++pos;
  if (pos == begin) reject("", "bad key path", text, kKeyPathForm);
  return text.substr(begin, pos - begin);
}

std::vector<PathStep> parse_key_path(const std::string& text) {
  std::vector<PathStep> steps;
  std::string path;
  std::size_t pos = 0;
  while (true) {
    const std::string key = parse_key(text, pos);
    path = child_key_path(path, key);
    steps.push_back({key, std::nullopt, path});
    while (pos < text.size() && text[pos] == '[') {
      const std::size_t index = parse_index(text, pos);
      path = element_key_path(path, index);
      steps.push_back({"", index, path});
    }
    if (pos == text.size()) return steps;
    if (text[pos] != '.') reject("", "bad key path", text, kKeyPathForm);
    ++pos;
  }
}

YAML::Node parse_value(const std::string& key_path, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& error) {
    reject(key_path, "the value is not valid YAML: " + error.msg, text, "a YAML value");
  }
}

Override parse_override(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) reject("", "malformed override, no '='", text, kOverrideForm);
  Override parsed;
  parsed.text = text;
  parsed.steps = parse_key_path(text.substr(0, equals));
  if (parsed.steps.front().key == kIncludeKey) {
    reject(kIncludeKey, "cannot be overridden: includes are read before --set is applied", text,
           "any other key");
  }
  parsed.value = parse_value(parsed.steps.back().path, text.substr(equals + 1));
  return parsed;
}

std::string kind_of(const YAML::Node& node) {
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a map";
  return "a single value";
}

// The child of `node` named by `step`, created (as an undefined node that becomes a map when
// written into) if it is a missing map key.
YAML::Node step_into(YAML::Node node, const PathStep& step, const std::string& parent_path,
                     const Override& override_given) {
  if (step.index) {
    if (!node.IsSequence() || *step.index >= node.size()) {
      const std::string allowed = node.IsSequence() && node.size() > 0
                                      ? "0.." + std::to_string(node.size() - 1)
                                      : "none: " + parent_path + " is not a non-empty sequence";
      reject(step.path, "no such entry", override_given.text, "indices " + allowed);
    }
    return node[*step.index];
  }
  if (node.IsDefined() && !node.IsMap() && !node.IsNull()) {
    reject(step.path, "cannot set a key inside " + parent_path + ", which is " + kind_of(node),
           override_given.text, "keys of maps");
  }
  return node[step.key];
}

void apply_override(const Override& override_given, ConfigTree& tree) {
  YAML::Node parent = tree.root;
  std::string parent_path;
  for (std::size_t i = 0; i + 1 < override_given.steps.size(); ++i) {
    const PathStep& step = override_given.steps[i];
    parent.reset(step_into(parent, step, parent_path, override_given));
    if (tree.origins.count(step.path) == 0) tree.origins[step.path] = {kOverrideSource, 0};
    parent_path = step.path;
  }
  const PathStep& last = override_given.steps.back();
  YAML::Node target = step_into(parent, last, parent_path, override_given);
  target = override_given.value;  // assignment through a handle writes into the tree
  erase_origins_at_and_below(last.path, tree.origins);
  record_origins(override_given.value, last.path, kOverrideSource, LineNumbers::kNone,
                 tree.origins);
}

}  // namespace

void apply_overrides(const std::vector<std::string>& overrides, ConfigTree& tree) {
  for (const std::string& text : overrides) apply_override(parse_override(text), tree);
}

}  // namespace deckloc::app
