#pragma once
// The names of the enum values in configuration text, shared by the reader and to_yaml so the two
// cannot drift apart.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

template <typename Enum>
struct Choice {
  const char* name;
  Enum value;
};

template <typename Enum>
using ChoiceTable = std::vector<Choice<Enum>>;

inline const ChoiceTable<BackendKind>& backend_choices() {
  static const ChoiceTable<BackendKind> choices = {{"replay", BackendKind::kReplay},
                                                   {"sim", BackendKind::kSim},
                                                   {"hardware", BackendKind::kHardware}};
  return choices;
}

inline const ChoiceTable<LoopMode>& loop_mode_choices() {
  static const ChoiceTable<LoopMode> choices = {{"lockstep", LoopMode::kLockStep},
                                                {"realtime", LoopMode::kRealTime}};
  return choices;
}

inline const ChoiceTable<TaskTrigger>& trigger_choices() {
  static const ChoiceTable<TaskTrigger> choices = {{"sensor", TaskTrigger::kSensor},
                                                   {"queue", TaskTrigger::kQueue},
                                                   {"periodic", TaskTrigger::kPeriodic}};
  return choices;
}

inline const ChoiceTable<BundleAdjustmentMode>& bundle_adjustment_mode_choices() {
  static const ChoiceTable<BundleAdjustmentMode> choices = {{"thread", BundleAdjustmentMode::kThread},
                                                            {"inline", BundleAdjustmentMode::kInline}};
  return choices;
}

inline const ChoiceTable<SeaStateKind>& sea_state_choices() {
  static const ChoiceTable<SeaStateKind> choices = {{"calm", SeaStateKind::kCalm},
                                                    {"moderate", SeaStateKind::kModerate},
                                                    {"rough", SeaStateKind::kRough}};
  return choices;
}

inline const ChoiceTable<LightingKind>& lighting_choices() {
  static const ChoiceTable<LightingKind> choices = {
      {"day", LightingKind::kDay},   {"dusk", LightingKind::kDusk}, {"night", LightingKind::kNight},
      {"fog", LightingKind::kFog},   {"glare", LightingKind::kGlare}};
  return choices;
}

inline const ChoiceTable<SimFaultKindConfig>& sim_fault_choices() {
  static const ChoiceTable<SimFaultKindConfig> choices = {
      {"lidar_dropout", SimFaultKindConfig::kLidarDropout},
      {"camera_freeze", SimFaultKindConfig::kCameraFreeze},
      {"lighting", SimFaultKindConfig::kLighting}};
  return choices;
}

inline const ChoiceTable<MountedSensor>& mounted_sensor_choices() {
  static const ChoiceTable<MountedSensor> choices = {{"camera", MountedSensor::kCamera},
                                                     {"lidar", MountedSensor::kLidar}};
  return choices;
}

template <typename Enum>
std::optional<Enum> find_choice(const ChoiceTable<Enum>& choices, std::string_view name) {
  for (const Choice<Enum>& choice : choices) {
    if (name == choice.name) return choice.value;
  }
  return std::nullopt;
}

// Every enum value has a name in its table, so this never falls through in practice.
template <typename Enum>
std::string choice_name(const ChoiceTable<Enum>& choices, Enum value) {
  for (const Choice<Enum>& choice : choices) {
    if (value == choice.value) return choice.name;
  }
  return "?";
}

// "replay|sim|hardware", for messages.
template <typename Enum>
std::string describe_choices(const ChoiceTable<Enum>& choices) {
  std::string text;
  for (const Choice<Enum>& choice : choices)
    text += (text.empty() ? "" : "|") + std::string(choice.name);
  return text;
}

}  // namespace deckloc::app
