#include "firmware_app/config/yaml_field_reader.hpp"

#include <algorithm>

namespace deckloc::app {

namespace {

constexpr std::size_t kTripleSize = 3;
// yaml-cpp tags a quoted scalar "!" and a plain one "?": "10" in quotes is text, not a number.
constexpr const char* kQuotedScalarTag = "!";
constexpr const char* kFlagAllowed = "true|false";

std::optional<bool> parse_flag(const std::string& text) {
  // The YAML 1.2 core schema spellings; "yes"/"on" (YAML 1.1) are too easy to misread.
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  return std::nullopt;
}

}  // namespace

FieldReader::FieldReader(const ConfigTree& tree, YAML::Node node, std::string key_path)
    : tree_(tree), node_(std::move(node)), key_path_(std::move(key_path)) {}

void FieldReader::read_number(const std::string& key, double& field, const NumberRange& range,
                              Need need) {
  const std::optional<YAML::Node> node = find(key, need, range.describe());
  if (node) field = number_at(path_of(key), *node, range, NumberKind::kReal);
}

void FieldReader::read_whole_number(const std::string& key, int& field, const NumberRange& range,
                                    Need need) {
  const std::optional<YAML::Node> node = find(key, need, range.describe());
  // Every whole-number range of the schema lies inside int, so the conversion is exact.
  if (node) field = static_cast<int>(number_at(path_of(key), *node, range, NumberKind::kWhole));
}

void FieldReader::read_flag(const std::string& key, bool& field) {
  const std::optional<YAML::Node> node = find(key, Need::kOptional, kFlagAllowed);
  if (!node) return;
  const std::string text =
      plain_text_of(path_of(key), *node, "expected true or false", kFlagAllowed);
  const std::optional<bool> flag = parse_flag(text);
  if (!flag) fail(path_of(key), "expected true or false", text, kFlagAllowed);
  field = *flag;
}

void FieldReader::read_text(const std::string& key, std::string& field, Need need) {
  const std::optional<YAML::Node> node = find(key, need, "text");
  if (!node) return;
  if (node->IsMap() || node->IsSequence()) {
    fail(path_of(key), "expected text", describe_value(*node), "a single value");
  }
  field = node->IsNull() ? std::string() : node->Scalar();  // `key:` with nothing = empty text
}

void FieldReader::read_triple(const std::string& key, std::array<double, 3>& field,
                              const std::array<NumberRange, 3>& ranges) {
  const std::string allowed = "[x, y, z] in " + ranges[0].describe() + ", " + ranges[1].describe() +
                              ", " + ranges[2].describe();
  const std::optional<YAML::Node> node = find(key, Need::kOptional, allowed);
  if (!node) return;
  if (!node->IsSequence() || node->size() != kTripleSize) {
    fail(path_of(key), "expected a sequence of exactly 3 numbers", describe_value(*node), allowed);
  }
  const YAML::Node& numbers = *node;
  for (std::size_t i = 0; i < kTripleSize; ++i) {
    field[i] =
        number_at(element_key_path(path_of(key), i), numbers[i], ranges[i], NumberKind::kReal);
  }
}

void FieldReader::read_triple_list(const std::string& key,
                                   std::vector<std::array<double, 3>>& field,
                                   const std::array<NumberRange, 3>& ranges, std::size_t min_count) {
  const std::string allowed = "at least " + std::to_string(min_count) + " entries [a, b, c] in " +
                              ranges[0].describe() + ", " + ranges[1].describe() + ", " +
                              ranges[2].describe();
  const std::optional<YAML::Node> node = find(key, Need::kOptional, allowed);
  if (!node) return;
  if (!node->IsSequence() || node->size() < min_count) {
    fail(path_of(key), "expected a sequence of at least " + std::to_string(min_count) + " triples",
         describe_value(*node), allowed);
  }
  std::vector<std::array<double, 3>> triples;
  for (std::size_t e = 0; e < node->size(); ++e) {
    const std::string entry_path = element_key_path(path_of(key), e);
    const YAML::Node entry = (*node)[e];
    if (!entry.IsSequence() || entry.size() != kTripleSize) {
      fail(entry_path, "expected a sequence of exactly 3 numbers", describe_value(entry), allowed);
    }
    std::array<double, 3> t{};
    for (std::size_t i = 0; i < kTripleSize; ++i) {
      t[i] = number_at(element_key_path(entry_path, i), entry[i], ranges[i], NumberKind::kReal);
    }
    triples.push_back(t);
  }
  field = std::move(triples);
}

FieldReader FieldReader::section(const std::string& key) {
  const std::optional<YAML::Node> node = find(key, Need::kOptional, "");
  return FieldReader(tree_, node ? *node : YAML::Node(YAML::NodeType::Null), path_of(key));
}

std::optional<YAML::Node> FieldReader::take(const std::string& key, Need need,
                                            const std::string& allowed) {
  return find(key, need, allowed);
}

void FieldReader::allow(const std::string& key) { known_keys_.push_back(key); }

bool FieldReader::has(const std::string& key) const {
  const YAML::Node& map = node_;  // const lookup: the non-const one inserts an undefined entry
  return map.IsMap() && map[key].IsDefined();
}

void FieldReader::finish() const {
  if (!node_.IsMap() && !node_.IsNull()) {
    fail(key_path_, "expected a map of keys", describe_value(node_), allowed_keys());
  }
  if (node_.IsMap()) {
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      if (std::find(known_keys_.begin(), known_keys_.end(), key) == known_keys_.end()) {
        fail(path_of(key), "unknown key", std::nullopt, allowed_keys());
      }
    }
  }
  for (const MissingKey& missing : missing_keys_) {
    fail(path_of(missing.key), "missing required key", std::nullopt, missing.allowed);
  }
}

void FieldReader::fail(const std::string& key_path, const std::string& problem,
                       std::optional<std::string> got, const std::string& allowed) const {
  throw_problem({tree_.origin_of(key_path), key_path, problem, std::move(got), allowed});
}

std::optional<YAML::Node> FieldReader::find(const std::string& key, Need need,
                                            const std::string& allowed) {
  known_keys_.push_back(key);
  if (has(key)) {
    const YAML::Node& map = node_;
    return map[key];
  }
  // A non-map node has no keys to miss; finish() reports its type instead.
  if (need == Need::kRequired && (node_.IsMap() || node_.IsNull())) {
    missing_keys_.push_back({key, allowed});
  }
  return std::nullopt;
}

std::string FieldReader::plain_text_of(const std::string& key_path, const YAML::Node& node,
                                       const std::string& expected,
                                       const std::string& allowed) const {
  if (!node.IsScalar()) fail(key_path, expected, describe_value(node), allowed);
  if (node.Tag() == kQuotedScalarTag) {
    fail(key_path, expected + ", not quoted text", node.Scalar(), allowed);
  }
  return node.Scalar();
}

double FieldReader::number_at(const std::string& key_path, const YAML::Node& node,
                              const NumberRange& range, NumberKind kind) const {
  const bool whole = kind == NumberKind::kWhole;
  const std::string expected = whole ? "expected a whole number" : "expected a number";
  const std::string allowed = range.describe();
  const std::string text = plain_text_of(key_path, node, expected, allowed);
  const std::optional<double> value = whole ? parse_whole_number(text) : parse_real_number(text);
  if (!value) fail(key_path, expected, text, allowed);
  if (!range.contains(*value)) fail(key_path, "out of range", text, allowed);
  return *value;
}

std::string FieldReader::allowed_keys() const {
  std::string keys;
  for (const std::string& key : known_keys_) keys += (keys.empty() ? "" : ", ") + key;
  return "keys: " + keys;
}

}  // namespace deckloc::app
