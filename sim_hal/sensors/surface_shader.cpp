#include "sim_hal/sensors/surface_shader.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::sim {

namespace {
// The veil is cut at this many Gaussian widths (exp(-8) = 3e-4 of its peak).
constexpr double kVeilCutoffWidths = 4.0;
// The sky is seen through this much air: clear air barely dims it, fog replaces it by fog gray.
constexpr double kSkyAirPathM = 1e4;
// Whole exponents up to this are raised by repeated squaring instead of std::pow, which cost a
// fifth of the frame time when every deck pixel had a (weak) highlight.
constexpr double kMaxSquaringExponent = 1024.0;

double power(double x, int exponent) {
  double result = 1.0;
  for (double base = x; exponent > 0; exponent >>= 1, base *= base) {
    if (exponent & 1) result *= base;
  }
  return result;
}
}  // namespace

SurfaceShader::SurfaceShader(const SceneLighting& lighting, const ShadingConfig& config)
    : light_(resolve_illumination(lighting)), config_(config) {
  if (light_.deck_lights_on) deck_lights_ = lighting.deck_lights;
  veil_inv_two_width_sq_ = 0.5 / (light_.veil_width_rad * light_.veil_width_rad);
  veil_cutoff_cos_ = std::cos(kVeilCutoffWidths * light_.veil_width_rad);
  // Fog hides the sky gradient as it hides everything else at long range.
  sky_transmittance_ = std::exp(-light_.extinction_per_m * kSkyAirPathM);
  const double e = config_.specular_exponent;
  integer_exponent_ = e >= 0.0 && e <= kMaxSquaringExponent && e == std::floor(e) ? static_cast<int>(e) : -1;
}

double SurfaceShader::highlight(double n_half) const {
  return integer_exponent_ >= 0 ? power(n_half, integer_exponent_)
                                : std::pow(n_half, config_.specular_exponent);
}

double SurfaceShader::surface(double albedo, float specular, const Eigen::Vector3d& point_D,
                              const Eigen::Vector3d& normal_D, const Eigen::Vector3d& ray) const {
  const double n_sun = normal_D.dot(light_.toward_sun_D);
  double irradiance = light_.ambient + light_.sun * std::max(0.0, n_sun);
  for (const DeckLight& lamp : deck_lights_) {
    const Eigen::Vector3d to_lamp = lamp.position_D - point_D;
    const double r2 = to_lamp.squaredNorm();
    const double n_lamp = normal_D.dot(to_lamp);  // |to_lamp| cos: divide by r once more
    if (n_lamp > 0.0) irradiance += lamp.intensity * n_lamp / (r2 * std::sqrt(r2));
  }
  double radiance = albedo * irradiance;
  if (specular > 0.f && light_.sun > 0.0 && n_sun > 0.0) {
    const Eigen::Vector3d half = (light_.toward_sun_D - ray).normalized();
    const double n_half = normal_D.dot(half);
    if (n_half > 0.0) {
      radiance += light_.specular_gain * specular * light_.sun *
                  highlight(n_half);
    }
  }
  return radiance;
}

double SurfaceShader::veil(const Eigen::Vector3d& ray) const {
  const double c = ray.dot(light_.toward_sun_D);
  if (light_.veil <= 0.0 || c < veil_cutoff_cos_) return 0.0;
  // angle^2 ~ 2 (1 - cos angle) for the small angles the veil spans.
  return light_.veil * std::exp(-2.0 * (1.0 - c) * veil_inv_two_width_sq_);
}

double SurfaceShader::through_air(double radiance, double range_m,
                                  const Eigen::Vector3d& ray) const {
  const double t = std::exp(-light_.extinction_per_m * range_m);
  return radiance * t + light_.fog_radiance * (1.0 - t) + veil(ray);
}

double SurfaceShader::sky(const Eigen::Vector3d& ray) const {
  const double up = std::clamp(ray.z(), 0.0, 1.0);
  const double clear = light_.sky_horizon + (light_.sky_zenith - light_.sky_horizon) * up;
  return clear * sky_transmittance_ + light_.fog_radiance * (1.0 - sky_transmittance_) + veil(ray);
}

void SurfaceShader::seen_on_plane(const simd::Double4& albedo, float specular, const simd::Vec3Lanes& point,
                                  const Eigen::Vector3d& normal_D, const simd::Vec3Lanes& dir,
                                  const simd::Double4& range_m, int count, float* out) const {
  using simd::Double2;
  using simd::Double4;
  // Lanes are built from their four scalars at once, never written one by one and read back as a
  // vector (that round trip through memory stalls on store forwarding).
  const auto lanes = [](auto&& f) { return Double4{Double2{f(0), f(1)}, Double2{f(2), f(3)}}; };
  const double n[3] = {normal_D.x(), normal_D.y(), normal_D.z()};
  const Eigen::Vector3d& sun_D = light_.toward_sun_D;
  // surface(), in its order of operations.
  const double n_sun = normal_D.dot(sun_D);
  Double4 irradiance = Double4::all(light_.ambient + light_.sun * std::max(0.0, n_sun));
  for (const DeckLight& lamp : deck_lights_) {
    const simd::Vec3Lanes to_lamp{lamp.position_D.x() - point.x, lamp.position_D.y() - point.y,
                                  lamp.position_D.z() - point.z};
    const Double4 r2 = to_lamp.x * to_lamp.x + to_lamp.y * to_lamp.y + to_lamp.z * to_lamp.z;
    Double4 n_lamp;
    simd::dot(n, to_lamp, n_lamp);
    const Double4 lit = lanes([&](int k) {
      return n_lamp[k] > 0.0 ? lamp.intensity * n_lamp[k] / (r2[k] * std::sqrt(r2[k])) : 0.0;
    });
    // Adding 0 where the lamp is behind the surface leaves the sum as surface() has it.
    irradiance = irradiance + lit;
  }
  Double4 radiance = albedo * irradiance;
  if (specular > 0.f && light_.sun > 0.0 && n_sun > 0.0) {
    // half = (toward_sun - ray).normalized(), as Eigen normalizes: divided by the norm when > 0.
    simd::Vec3Lanes half{sun_D.x() - dir.x, sun_D.y() - dir.y, sun_D.z() - dir.z};
    const Double4 half_sq = half.x * half.x + half.y * half.y + half.z * half.z;
    const Double4 half_norm = lanes([&](int k) { return half_sq[k] > 0.0 ? std::sqrt(half_sq[k]) : 1.0; });
    half = {half.x / half_norm, half.y / half_norm, half.z / half_norm};
    Double4 n_half;
    simd::dot(n, half, n_half);
    Double4 highlight_v = Double4::all(1.0);  // power(): the same products for every lane
    if (integer_exponent_ >= 0) {
      Double4 base = n_half;
      for (int e = integer_exponent_; e > 0; e >>= 1, base *= base) {
        if (e & 1) highlight_v *= base;
      }
    } else {
      highlight_v = lanes([&](int k) { return std::pow(n_half[k], config_.specular_exponent); });
    }
    const double peak = light_.specular_gain * specular * light_.sun;
    const Double4 gloss = lanes([&](int k) { return n_half[k] > 0.0 ? peak * highlight_v[k] : 0.0; });
    // Adding 0 to a radiance (>= 0) leaves it as surface() has it.
    radiance = radiance + gloss;
  }
  // through_air() and veil().
  Double4 c;
  const double s[3] = {sun_D.x(), sun_D.y(), sun_D.z()};
  simd::dot(s, dir, c);
  for (int k = 0; k < count; ++k) {
    const double t = std::exp(-light_.extinction_per_m * range_m[k]);
    const double veil_k = light_.veil <= 0.0 || c[k] < veil_cutoff_cos_
                              ? 0.0
                              : light_.veil * std::exp(-2.0 * (1.0 - c[k]) * veil_inv_two_width_sq_);
    out[k] = static_cast<float>(radiance[k] * t + light_.fog_radiance * (1.0 - t) + veil_k);
  }
}

}  // namespace deckloc::sim
