#pragma once
#include <string>

namespace deckloc::app {

// Parses a whole command-line value as an integer in [lo, hi]. Returns empty on success, or one
// line naming the flag, the value and the allowed range.
std::string parse_integer_argument(const std::string& flag, const std::string& value, long lo,
                                   long hi, long& out);

}  // namespace deckloc::app
