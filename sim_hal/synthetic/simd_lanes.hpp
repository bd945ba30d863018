#pragma once
// Four-lane SIMD values through GCC's portable vector extension (SSE2 on x86-64, NEON on arm64):
// the same IEEE operations as scalar code, four at a time, so a lane computed with them equals the
// scalar result bit for bit when the operations come in the same order (no FMA contraction is
// enabled in the build).
#include <array>
#include <cstdint>

namespace deckloc::sim::simd {

inline constexpr int kLanes = 4;
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
using Float2 = float __attribute__((vector_size(8)));
using Double2 = double __attribute__((vector_size(16)));

// Four double lanes as two SSE2-width registers. (GCC's own 32-byte vectors, lowered without AVX,
// build every scalar broadcast through the stack; the store-to-load forwarding stalls made them
// slower than scalar code though they ran fewer instructions.)
struct Double4 {
  Double2 lo, hi;
  static Double4 all(double s) { return {Double2{s, s}, Double2{s, s}}; }
  double operator[](int k) const { return k < 2 ? lo[k] : hi[k - 2]; }
  void set(int k, double value) {
    if (k < 2) {
      lo[k] = value;
    } else {
      hi[k - 2] = value;
    }
  }
  Double4& operator*=(const Double4& o) {
    lo *= o.lo;
    hi *= o.hi;
    return *this;
  }
};
inline Double4 operator+(const Double4& a, const Double4& b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Double4 operator-(const Double4& a, const Double4& b) { return {a.lo - b.lo, a.hi - b.hi}; }
inline Double4 operator*(const Double4& a, const Double4& b) { return {a.lo * b.lo, a.hi * b.hi}; }
inline Double4 operator/(const Double4& a, const Double4& b) { return {a.lo / b.lo, a.hi / b.hi}; }
inline Double4 operator+(const Double4& a, double s) { return {a.lo + s, a.hi + s}; }
inline Double4 operator-(const Double4& a, double s) { return {a.lo - s, a.hi - s}; }
inline Double4 operator*(const Double4& a, double s) { return {a.lo * s, a.hi * s}; }
inline Double4 operator/(const Double4& a, double s) { return {a.lo / s, a.hi / s}; }
inline Double4 operator+(double s, const Double4& a) { return {s + a.lo, s + a.hi}; }
inline Double4 operator-(double s, const Double4& a) { return {s - a.lo, s - a.hi}; }
inline Double4 operator*(double s, const Double4& a) { return {s * a.lo, s * a.hi}; }
inline Double4 operator/(double s, const Double4& a) { return {s / a.lo, s / a.hi}; }

// std::max(a, s) and std::min(a, s) per lane, NaN handling included: x86's maxpd (x, y) is
// x > y ? x : y and minpd (x, y) is x < y ? x : y, one instruction where the portable select
// takes four without SSE4.1.
inline Double2 max2(const Double2& a, const Double2& b) {  // (a < b) ? b : a
#if defined(__SSE2__)
  return __builtin_ia32_maxpd(b, a);
#else
  return a < b ? b : a;
#endif
}
inline Double2 min2(const Double2& a, const Double2& b) {  // (b < a) ? b : a
#if defined(__SSE2__)
  return __builtin_ia32_minpd(b, a);
#else
  return b < a ? b : a;
#endif
}
inline Double4 max(const Double4& a, double s) {
  const Double2 b = {s, s};
  return {max2(a.lo, b), max2(a.hi, b)};
}
inline Double4 min(const Double4& a, double s) {
  const Double2 b = {s, s};
  return {min2(a.lo, b), min2(a.hi, b)};
}

// static_cast<long long>(x >= 0 ? x + 0.5 : x - 0.5) per lane, for |x| < 2^31 (the conversion
// truncates to 32 bits in a lane): the nearest integer, halves away from zero.
inline Double4 nearest_integer(const Double4& x) {
  using Int2 = std::int32_t __attribute__((vector_size(8)));
  const auto round2 = [](const Double2& v) {
    const Double2 half = {0.5, 0.5}, zero = {0.0, 0.0};
    const Double2 shifted = v >= zero ? v + half : v - half;
    return __builtin_convertvector(__builtin_convertvector(shifted, Int2), Double2);
  };
  return {round2(x.lo), round2(x.hi)};
}

inline Double4 load(const std::array<double, kLanes>& a) { return {Double2{a[0], a[1]}, Double2{a[2], a[3]}}; }
inline Double4 load(const std::array<float, kLanes>& a) {
  return {Double2{a[0], a[1]}, Double2{a[2], a[3]}};  // float to double is exact
}
inline void store(const Double4& v, std::array<double, kLanes>& a) { a = {v.lo[0], v.lo[1], v.hi[0], v.hi[1]}; }
// The float lanes widened to double.
inline Double4 widen(const Float4& f) {
  return {__builtin_convertvector(__builtin_shufflevector(f, f, 0, 1), Double2),
          __builtin_convertvector(__builtin_shufflevector(f, f, 2, 3), Double2)};
}
inline Float4 narrow(const Double4& d) {
  const Float2 lo = __builtin_convertvector(d.lo, Float2), hi = __builtin_convertvector(d.hi, Float2);
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3);
}

// A 3-vector per lane, components in separate registers.
struct Vec3Lanes {
  Double4 x, y, z;
};
// a . b in Eigen's order for a 3-vector, (a0 b0 + a1 b1) + a2 b2, with `a` the same in all lanes.
inline void dot(const double (&a)[3], const Vec3Lanes& b, Double4& out) { out = a[0] * b.x + a[1] * b.y + a[2] * b.z; }

}  // namespace deckloc::sim::simd
