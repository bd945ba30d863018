#include "firmware_app/can/can_signal.hpp"

#include <cmath>

namespace deckloc::app::can {
namespace {

std::uint64_t payload_word(const Payload& p) {
  std::uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | p[static_cast<std::size_t>(i)];
  return w;
}

void store_word(std::uint64_t w, Payload& p) {
  for (std::size_t i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(w >> (8 * i));
}

std::uint64_t field_mask(int length) { return length >= 64 ? ~0ull : ((1ull << length) - 1); }

std::int64_t raw_min(const SignalSpec& s) { return s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0; }
std::int64_t raw_max(const SignalSpec& s) {
  return s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : static_cast<std::int64_t>(field_mask(s.length));
}

}  // namespace

bool pack_raw(const SignalSpec& s, std::int64_t raw, Payload& payload) {
  bool clamped = false;
  if (raw < raw_min(s)) raw = raw_min(s), clamped = true;
  if (raw > raw_max(s)) raw = raw_max(s), clamped = true;
  const std::uint64_t mask = field_mask(s.length) << s.start_bit;
  std::uint64_t w = payload_word(payload) & ~mask;
  w |= (static_cast<std::uint64_t>(raw) << s.start_bit) & mask;
  store_word(w, payload);
  return clamped;
}

bool pack_signal(const SignalSpec& s, double value, Payload& payload) {
  bool saturated = false;
  if (std::isnan(value)) {
    value = s.minimum;
    saturated = true;
  } else if (value < s.minimum) {
    value = s.minimum;
    saturated = true;
  } else if (value > s.maximum) {
    value = s.maximum;
    saturated = true;
  }
  const auto raw = static_cast<std::int64_t>(std::llround((value - s.offset) / s.factor));
  // The limits are on the raw grid of the DBC, so rounding inside them never leaves the field.
  return pack_raw(s, raw, payload) || saturated;
}

std::int64_t unpack_raw(const SignalSpec& s, const Payload& payload) {
  const std::uint64_t bits = (payload_word(payload) >> s.start_bit) & field_mask(s.length);
  if (s.is_signed && (bits >> (s.length - 1)) != 0) {
    return static_cast<std::int64_t>(bits | ~field_mask(s.length));
  }
  return static_cast<std::int64_t>(bits);
}

double unpack_signal(const SignalSpec& s, const Payload& payload) {
  return static_cast<double>(unpack_raw(s, payload)) * s.factor + s.offset;
}

}  // namespace deckloc::app::can
