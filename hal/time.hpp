#pragma once
// One monotonic time base for the whole system: int64 nanoseconds. Every sample carries its
// capture time in this base (DESIGN.md, Conventions).
#include <cstdint>

namespace deckloc {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;
inline constexpr TimeNs kNsPerMillisecond = 1'000'000;

constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
constexpr TimeNs from_seconds(double s) {
  return static_cast<TimeNs>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace deckloc
