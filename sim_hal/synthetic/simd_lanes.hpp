#pragma once
// Four-lane SIMD values through GCC's portable vector extension (SSE2 on x86-64, NEON on arm64):
// the same IEEE operations as scalar code, four at a time, so a lane computed with them equals the
// scalar result bit for bit when the operations come in the same order (no FMA contraction is
// enabled in the build). Double4 spans two SSE2 registers; functions never take or return it by
// value (that would change the x86-64 ABI without AVX), only by reference.
#include <array>
#include <cstdint>

namespace deckloc::sim::simd {

inline constexpr int kLanes = 4;
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));

inline void load(const std::array<double, kLanes>& a, Double4& v) { v = Double4{a[0], a[1], a[2], a[3]}; }
inline void store(const Double4& v, std::array<double, kLanes>& a) { a = {v[0], v[1], v[2], v[3]}; }

// A 3-vector per lane, components in separate registers.
struct Vec3Lanes {
  Double4 x, y, z;
};
// a . b in Eigen's order for a 3-vector, (a0 b0 + a1 b1) + a2 b2, with `a` the same in all lanes.
inline void dot(const double (&a)[3], const Vec3Lanes& b, Double4& out) { out = a[0] * b.x + a[1] * b.y + a[2] * b.z; }

}  // namespace deckloc::sim::simd
