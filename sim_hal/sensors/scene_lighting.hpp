#pragma once
// How the deck is lit for the stereo renderer: the weather/time-of-day condition, the sun, fog and
// the camera exposure. Radiance is in "scene units": a white (albedo 1) Lambertian surface facing
// the day sun at zenith reflects about 1; the exposure maps radiance to gray levels.
#include <vector>

#include <Eigen/Core>

namespace deckloc::sim {

enum class LightingCondition {
  kDay,    // sun and blue-ish sky, clear air
  kDusk,   // low sun, dim sky, deck lights on
  kNight,  // no sun, starlight ambient, deck lights only
  kFog,    // diffuse light, exponential attenuation toward fog gray (fog_visibility_m)
  kGlare,  // day with a strong veil around the sun and strong specular highlights
};

enum class ExposureMode { kAuto, kFixed };

struct ExposureConfig {
  ExposureMode mode = ExposureMode::kAuto;
  double fixed_gain = 1.0;         // kFixed: radiance 1 maps to full scale (255) at gain 1
  double target_mean_gray = 110.0; // kAuto: gain that brings the metered mean gray here ...
  double min_gain = 0.25;          // ... clamped to the sensor's analog gain range, so a night
  double max_gain = 8.0;           //     frame stays dark and grainy instead of turning gray
  // kAuto meters the rows below this fraction of the image height (the deck, not the sky) ...
  double metered_from_row_fraction = 0.5;
  // ... and is clip-aware: the gain is lowered until at most highlight_fraction of the pair's
  // pixels are exposed above highlight_gray, so a bright sky stays bright, not a flat 255.
  double highlight_fraction = 0.10;
  double highlight_gray = 245.0;
};

// A floodlight on the island or deck edge: irradiance at distance r is intensity / r^2 (no
// shadows: the renderer casts no shadow rays, to stay fast).
struct DeckLight {
  Eigen::Vector3d position_D = Eigen::Vector3d::Zero();
  double intensity = 0.0;  // scene units x m^2
};

// Four floodlights along the starboard island side, 12 m up, 40 m apart: at 15 m they light the
// deck about as much as the dusk sky.
std::vector<DeckLight> default_deck_lights();

struct SceneLighting {
  LightingCondition condition = LightingCondition::kDay;
  double sun_elevation_deg = 45.0;  // above the deck plane
  double sun_azimuth_deg = 30.0;    // from D +x (bow) toward +y (port)
  // Meteorological visibility in fog (Koschmieder: 2 % contrast left at this range). Other
  // conditions see clear air (clear_air_visibility_m).
  double fog_visibility_m = 150.0;
  double clear_air_visibility_m = 20000.0;
  ExposureConfig exposure;
  std::vector<DeckLight> deck_lights = default_deck_lights();  // lit at dusk and night
};

// The condition resolved into the numbers the shader uses (see scene_lighting.cpp for the
// per-condition values and why).
struct Illumination {
  Eigen::Vector3d toward_sun_D = Eigen::Vector3d::UnitZ();  // unit
  double sun = 0.0;              // irradiance of a surface facing the sun
  double ambient = 0.0;          // sky light, independent of the normal
  double sky_horizon = 0.0;      // sky radiance at the horizon ...
  double sky_zenith = 0.0;       // ... and straight up (linear in sin(elevation) between)
  double extinction_per_m = 0.0; // fog/haze: transmittance exp(-extinction * range)
  double fog_radiance = 0.0;     // what fully attenuated light turns into
  double veil = 0.0;             // lens glare: added radiance looking straight at the sun ...
  double veil_width_rad = 0.0;   // ... falling off as a Gaussian in the angle to it
  double specular_gain = 0.0;    // multiplies the material's `specular`
  bool deck_lights_on = false;
};

Illumination resolve_illumination(const SceneLighting& lighting);

}  // namespace deckloc::sim
