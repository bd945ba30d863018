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

namespace deckloc::sim {

// Runs fn(thread_index, row_begin, row_end) over [0, rows) cut into chunks of chunk_rows rows,
// dealt to `threads` threads round-robin (chunk k to thread k mod n). The work per row of a
// camera image is uneven (sky rows are cheap, deck rows dear); interleaving balances it where
// contiguous halves would leave one core idle. The chunking does not depend on `threads`.
template <typename Fn>
void for_interleaved_row_chunks(int rows, int threads, int chunk_rows, Fn&& fn) {
  const int chunks = (rows + chunk_rows - 1) / chunk_rows;
  const int n = std::clamp(threads, 1, std::max(chunks, 1));
  auto run = [&](int t) {
    for (int k = t; k < chunks; k += n) fn(t, k * chunk_rows, std::min(rows, (k + 1) * chunk_rows));
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) workers.emplace_back(run, t);
  run(0);
  for (std::thread& w : workers) w.join();
}

}  // namespace deckloc::sim
