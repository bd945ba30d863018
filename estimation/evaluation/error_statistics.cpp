#include "estimation/evaluation/error_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::est {

ErrorStatistics summarize_errors(std::vector<double> errors) {
  ErrorStatistics stats;
  stats.count = errors.size();
  if (errors.empty()) return stats;

  double sum = 0.0;
  double sum_of_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_of_squares += e * e;
    stats.max = std::max(stats.max, e);
  }
  const double n = static_cast<double>(errors.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_of_squares / n);

  const auto upper_middle = errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2);
  std::nth_element(errors.begin(), upper_middle, errors.end());
  stats.median = *upper_middle;
  if (errors.size() % 2 == 0) {
    // After nth_element everything before upper_middle is <= it; the largest of those is the
    // lower middle value.
    const double lower_middle = *std::max_element(errors.begin(), upper_middle);
    stats.median = 0.5 * (lower_middle + stats.median);
  }
  return stats;
}

}  // namespace deckloc::est
