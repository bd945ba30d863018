#pragma once
// Numbers in configuration text: strict parsing (the whole text must be the number; no NaN or
// infinity, which no range check could catch), the allowed interval of each field, and the
// shortest text that reads back to the same double (so to_yaml round-trips exactly).
#include <optional>
#include <string>
#include <string_view>

namespace deckloc::app {

// An allowed interval, closed or open at either end; shown in messages as "[0, 10]" or "(0, 240]".
struct NumberRange {
  double min = 0;
  double max = 0;
  bool min_open = false;
  bool max_open = false;

  static constexpr NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  // (lo, hi]: for rates and periods, where 0 means nothing sensible.
  static constexpr NumberRange above(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double value) const;
  std::string describe() const;
};

// A finite decimal number as YAML writes it: "10", "-0.5", "+2", "1e-3". nullopt otherwise.
std::optional<double> parse_real_number(std::string_view text);
// A whole number: optional sign and digits only ("1.0" and "1e3" are not). Returned as a double so
// that a huge value is reported as out of range rather than as not a number.
std::optional<double> parse_whole_number(std::string_view text);

// Whole values as integers ("2000000", not "2e+06"), others as the shortest round-trip text.
std::string format_number(double value);

}  // namespace deckloc::app
