#include "sim_hal/sensors/scene_lighting.hpp"

#include <cmath>

namespace deckloc::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Koschmieder: visibility V is where contrast drops to 2 %, so extinction = -ln(0.02) / V.
constexpr double kKoschmiederLn = 3.912;

// Per-condition light levels (scene units, see scene_lighting.hpp). Day: sun 0.75 + sky 0.25
// lights an upward white surface at 1 when the sun is at zenith. Dusk and night drop by the
// factors a camera sees (about 10x and 100x below day). Fog turns the sun into diffuse light.
struct ConditionPreset {
  double sun, ambient, sky_horizon, sky_zenith, veil, veil_width_deg, specular_gain;
  bool deck_lights_on;
};

ConditionPreset preset(LightingCondition condition) {
  switch (condition) {
    case LightingCondition::kDusk:
      return {0.20, 0.06, 0.30, 0.10, 0.20, 4.0, 1.0, true};
    case LightingCondition::kNight:
      return {0.0, 0.008, 0.010, 0.004, 0.0, 4.0, 0.0, true};
    case LightingCondition::kFog:
      return {0.10, 0.45, 0.60, 0.60, 0.05, 10.0, 0.2, false};
    case LightingCondition::kGlare:
      return {0.75, 0.25, 0.85, 0.50, 1.50, 6.0, 4.0, false};
    case LightingCondition::kDay:
    default:
      return {0.75, 0.25, 0.85, 0.50, 0.15, 3.0, 1.0, false};
  }
}

}  // namespace

std::vector<DeckLight> default_deck_lights() {
  constexpr double kHeightM = 12.0, kStarboardY = -15.0, kSpacingM = 40.0, kIntensity = 12.0;
  std::vector<DeckLight> lights;
  for (int i = -1; i <= 2; ++i) lights.push_back({{i * kSpacingM, kStarboardY, kHeightM}, kIntensity});
  return lights;
}

Illumination resolve_illumination(const SceneLighting& lighting) {
  const ConditionPreset p = preset(lighting.condition);
  const double el = lighting.sun_elevation_deg * kDegToRad;
  const double az = lighting.sun_azimuth_deg * kDegToRad;
  Illumination out;
  out.toward_sun_D =
      Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  // Below the horizon the sun lights nothing directly.
  out.sun = el > 0.0 ? p.sun : 0.0;
  out.ambient = p.ambient;
  out.sky_horizon = p.sky_horizon;
  out.sky_zenith = p.sky_zenith;
  const bool fog = lighting.condition == LightingCondition::kFog;
  out.extinction_per_m =
      kKoschmiederLn / (fog ? lighting.fog_visibility_m : lighting.clear_air_visibility_m);
  out.fog_radiance = p.sky_horizon;  // haze and fog take the colour of the horizon sky
  out.veil = el > 0.0 ? p.veil : 0.0;
  out.veil_width_rad = p.veil_width_deg * kDegToRad;
  out.specular_gain = p.specular_gain;
  out.deck_lights_on = p.deck_lights_on;
  return out;
}

}  // namespace deckloc::sim
