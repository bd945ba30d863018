#include "firmware_app/config/config_numbers.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace deckloc::app {

namespace {

// Whole values below this magnitude print exactly as integers; beyond it doubles skip integers.
constexpr double kLargestExactInteger = 9007199254740992.0;  // 2^53
// Enough for the longest shortest-round-trip double ("-2.2250738585072014e-308").
constexpr std::size_t kNumberTextCapacity = 32;

// from_chars does not take the leading '+' that YAML allows.
std::string_view without_plus_sign(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  return text;
}

bool is_whole_number_text(std::string_view text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) text.remove_prefix(1);
  if (text.empty()) return false;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

}  // namespace

bool NumberRange::contains(double value) const {
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

std::string NumberRange::describe() const {
  return std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
         (max_open ? ")" : "]");
}

std::optional<double> parse_real_number(std::string_view text) {
  text = without_plus_sign(text);
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<double> parse_whole_number(std::string_view text) {
  if (!is_whole_number_text(text)) return std::nullopt;
  return parse_real_number(text);
}

std::string format_number(double value) {
  if (std::nearbyint(value) == value && std::abs(value) < kLargestExactInteger) {
    return std::to_string(static_cast<long long>(value));
  }
  std::array<char, kNumberTextCapacity> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

}  // namespace deckloc::app
