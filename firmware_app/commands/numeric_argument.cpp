#include "firmware_app/commands/numeric_argument.hpp"

#include <cerrno>
#include <cstdlib>

namespace deckloc::app {

std::string parse_integer_argument(const std::string& flag, const std::string& value, long lo,
                                   long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    return flag + ": '" + value + "' is not an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]";
  }
  out = v;
  return {};
}

}  // namespace deckloc::app
