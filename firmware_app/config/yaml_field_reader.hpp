#pragma once
// Reads the keys of one YAML map into typed fields, checking each value's type and range.
//
// The reader remembers every key it was asked about; finish() then rejects any other key by its
// full path, listing the allowed ones, and reports required keys that were absent. A missing
// optional key leaves the field as it was: the struct's initialiser is the default, as
// config_types.hpp documents. Unknown keys are reported before missing ones, so a misspelt
// required key is named as the misspelling rather than as missing.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware_app/config/config_choices.hpp"
#include "firmware_app/config/config_numbers.hpp"
#include "firmware_app/config/config_tree.hpp"

namespace deckloc::app {

enum class Need { kOptional, kRequired };

class FieldReader {
 public:
  // `node` is the map at key_path; an absent or empty (null) node is a map without keys, and
  // anything else is reported by finish() as the wrong type.
  FieldReader(const ConfigTree& tree, YAML::Node node, std::string key_path);

  void read_number(const std::string& key, double& field, const NumberRange& range,
                   Need need = Need::kOptional);
  void read_whole_number(const std::string& key, int& field, const NumberRange& range,
                         Need need = Need::kOptional);
  void read_flag(const std::string& key, bool& field);
  void read_text(const std::string& key, std::string& field, Need need = Need::kOptional);
  // Exactly three numbers, [x, y, z], each in its range.
  void read_triple(const std::string& key, std::array<double, 3>& field,
                   const std::array<NumberRange, 3>& ranges);

  // A sequence of [a, b, c] triples (e.g. waypoints), each number in its range; at least
  // `min_count` of them when the key is given.
  void read_triple_list(const std::string& key, std::vector<std::array<double, 3>>& field,
                        const std::array<NumberRange, 3>& ranges, std::size_t min_count);

  template <typename Enum>
  void read_choice(const std::string& key, Enum& field, const ChoiceTable<Enum>& choices,
                   Need need = Need::kOptional) {
    const std::string allowed = describe_choices(choices);
    const std::optional<YAML::Node> node = find(key, need, allowed);
    if (!node) return;
    const std::string name = plain_text_of(key, *node, "expected one of the names", allowed);
    const std::optional<Enum> value = find_choice(choices, name);
    if (!value) fail(path_of(key), "unknown choice", name, allowed);
    field = *value;
  }

  // A nested map, read by its own reader (which the caller must finish()).
  FieldReader section(const std::string& key);
  // A key whose value the caller reads itself (the thread table); nullopt when absent.
  std::optional<YAML::Node> take(const std::string& key, Need need, const std::string& allowed);
  // A key the schema allows here but that is consumed before reading (the include).
  void allow(const std::string& key);
  bool has(const std::string& key) const;

  // Rejects a non-map node, unknown keys and missing required keys, in that order.
  void finish() const;

  std::string path_of(const std::string& key) const { return child_key_path(key_path_, key); }
  [[noreturn]] void fail(const std::string& key_path, const std::string& problem,
                         std::optional<std::string> got, const std::string& allowed) const;

 private:
  struct MissingKey {
    std::string key;
    std::string allowed;
  };

  // The value under key, or nullopt when absent (noting it as missing when required).
  std::optional<YAML::Node> find(const std::string& key, Need need, const std::string& allowed);
  // The text of a plain (unquoted) scalar, as numbers, flags and names must be.
  std::string plain_text_of(const std::string& key_path, const YAML::Node& node,
                            const std::string& expected, const std::string& allowed) const;
  enum class NumberKind { kReal, kWhole };
  double number_at(const std::string& key_path, const YAML::Node& node, const NumberRange& range,
                   NumberKind kind) const;
  std::string allowed_keys() const;

  const ConfigTree& tree_;
  YAML::Node node_;
  std::string key_path_;
  std::vector<std::string> known_keys_;
  std::vector<MissingKey> missing_keys_;
};

}  // namespace deckloc::app
