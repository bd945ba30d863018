#pragma once
// A single-writer, many-reader slot for a small trivially copyable value (a sequence lock): the
// writer never waits and a reader never sees a torn value. The calibration task hands its
// extrinsic to fusion through one.
//
// The sequence counter is odd while a write is in progress. A reader loads it, copies the words,
// and loads it again; when the two loads differ (or the first was odd) a write overlapped and it
// copies again. The value lives in atomic words accessed with relaxed order, so the overlapping
// accesses are not data races; the fences order the words against the counter (the seqlock of
// H.-J. Boehm, "Can seqlocks get along with programming language memory models?", 2012).
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace deckloc::app {

template <typename T>
class SeqlockSlot {
  static_assert(std::is_trivially_copyable_v<T>, "SeqlockSlot holds trivially copyable values only");
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  SeqlockSlot() {
    for (auto& w : words_) w.store(0, std::memory_order_relaxed);
  }

  // Writer only (one thread). The version readers see afterwards is one higher.
  void publish(const T& value) {
    std::array<std::uint64_t, kWords> raw{};
    std::memcpy(raw.data(), &value, sizeof(T));
    const std::uint64_t s = sequence_.load(std::memory_order_relaxed);
    sequence_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(raw[i], std::memory_order_relaxed);
    sequence_.store(s + 2, std::memory_order_release);
  }

  // Number of values published so far (0: none yet).
  std::uint64_t version() const { return sequence_.load(std::memory_order_acquire) / 2; }

  // Copies the latest value into `out` and returns its version (0 and `out` untouched when nothing
  // was published yet). Retries while a write overlaps; the writer publishes rarely, so a reader
  // spins at most a few times.
  std::uint64_t read(T& out) const {
    std::array<std::uint64_t, kWords> raw{};
    for (;;) {
      const std::uint64_t s0 = sequence_.load(std::memory_order_acquire);
      if (s0 & 1U) continue;
      if (s0 == 0) return 0;
      for (std::size_t i = 0; i < kWords; ++i) raw[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) == s0) {
        std::memcpy(static_cast<void*>(&out), raw.data(), sizeof(T));
        return s0 / 2;
      }
    }
  }

 private:
  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_;
};

}  // namespace deckloc::app
