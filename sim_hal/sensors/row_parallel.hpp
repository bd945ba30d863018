#pragma once
// Runs fn(thread_index, row_begin, row_end) over [0, rows) split into `threads` contiguous
// chunks whose starts are multiples of `alignment`; the calling thread takes the first chunk.
#include <algorithm>
#include <thread>
#include <vector>

namespace deckloc::sim {

template <typename Fn>
void for_row_chunks(int rows, int threads, int alignment, Fn&& fn) {
  const int units = (rows + alignment - 1) / alignment;
  const int n = std::clamp(threads, 1, std::max(units, 1));
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(n - 1));
  auto chunk = [&](int t) {
    const int begin = std::min(rows, (units * t / n) * alignment);
    const int end = std::min(rows, (units * (t + 1) / n) * alignment);
    fn(t, begin, end);
  };
  for (int t = 1; t < n; ++t) workers.emplace_back(chunk, t);
  chunk(0);
  for (std::thread& w : workers) w.join();
}

}  // namespace deckloc::sim
