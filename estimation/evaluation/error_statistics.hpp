#pragma once
// Summary figures of a series of non-negative errors: the set every trajectory benchmark prints
// (the TUM RGB-D tools report RMSE, mean, median and max). count == 0 means "no data": the figures
// are then 0 and must be reported as absent, never read as a perfect score.
#include <cstddef>
#include <vector>

namespace deckloc::est {

struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  // for an even count, the mean of the two middle values
  double max = 0.0;
};

// Taken by value: the copy is partially sorted to find the median.
ErrorStatistics summarize_errors(std::vector<double> errors);

}  // namespace deckloc::est
