#include "firmware_app/config/sim_events_reader.hpp"

#include "firmware_app/config/yaml_field_reader.hpp"

namespace deckloc::app {
namespace {

constexpr NumberRange kEventStartS = NumberRange::closed(0, 3600);
constexpr NumberRange kEventDurationS = NumberRange::above(0, 3600);
constexpr NumberRange kRampS = NumberRange::above(0, 10);
// A mount shift is a knock or a loosened bracket: centimetres and degrees, not a new mount.
constexpr NumberRange kShiftM = NumberRange::closed(-1, 1);
constexpr NumberRange kShiftDeg = NumberRange::closed(-10, 10);

template <typename Entry, typename ReadEntry>
std::vector<Entry> read_list(const ConfigTree& tree, const YAML::Node& list,
                             const std::string& key_path, const std::string& shape,
                             ReadEntry&& read_entry) {
  if (!list.IsSequence()) {
    FieldReader(tree, YAML::Node(YAML::NodeType::Null), key_path)
        .fail(key_path, "expected a sequence", describe_value(list), shape);
  }
  std::vector<Entry> entries;
  for (std::size_t i = 0; i < list.size(); ++i) {
    FieldReader entry(tree, list[i], element_key_path(key_path, i));
    entries.push_back(read_entry(entry));
    entry.finish();
  }
  return entries;
}

}  // namespace

std::vector<SimFaultConfig> read_sim_faults(const ConfigTree& tree, const YAML::Node& list,
                                            const std::string& key_path) {
  return read_list<SimFaultConfig>(
      tree, list, key_path, "entries {kind, start_s, duration_s[, lighting]}", [](FieldReader& e) {
        SimFaultConfig f;
        e.read_choice("kind", f.kind, sim_fault_choices(), Need::kRequired);
        e.read_number("start_s", f.start_s, kEventStartS, Need::kRequired);
        e.read_number("duration_s", f.duration_s, kEventDurationS, Need::kRequired);
        e.read_choice("lighting", f.lighting, lighting_choices());
        return f;
      });
}

std::vector<MountShiftConfig> read_mount_shifts(const ConfigTree& tree, const YAML::Node& list,
                                                const std::string& key_path) {
  return read_list<MountShiftConfig>(
      tree, list, key_path, "entries {sensor, start_s, ramp_s, xyz_m, rpy_deg}", [](FieldReader& e) {
        MountShiftConfig m;
        e.read_choice("sensor", m.sensor, mounted_sensor_choices(), Need::kRequired);
        e.read_number("start_s", m.start_s, kEventStartS, Need::kRequired);
        e.read_number("ramp_s", m.ramp_s, kRampS);
        e.read_triple("xyz_m", m.step.xyz_m, {kShiftM, kShiftM, kShiftM});
        e.read_triple("rpy_deg", m.step.rpy_deg, {kShiftDeg, kShiftDeg, kShiftDeg});
        return m;
      });
}

}  // namespace deckloc::app
