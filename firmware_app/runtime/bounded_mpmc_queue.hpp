#pragma once
// A bounded lock-free queue after D. Vyukov's design: every cell carries a sequence number that
// says whether it is free for the producer at position p (seq == p) or full for the consumer
// (seq == p + 1). Storage is allocated once in the constructor and never grows.
//
// It is multi-producer/multi-consumer on purpose even though the pipeline uses it between one
// producer and one consumer: drop-oldest needs the producer to take the oldest entry away while
// the consumer may be popping at the same time, which is a second consumer.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <utility>

namespace deckloc::app {

template <typename T>
class BoundedMpmcQueue {
 public:
  explicit BoundedMpmcQueue(std::size_t capacity)
      : capacity_(capacity),
        cell_count_(std::max<std::size_t>(capacity, kMinCells)),
        cells_(std::make_unique<Cell[]>(cell_count_)) {
    for (std::size_t i = 0; i < cell_count_; ++i) cells_[i].sequence.store(i, std::memory_order_relaxed);
  }
  BoundedMpmcQueue(const BoundedMpmcQueue&) = delete;
  BoundedMpmcQueue& operator=(const BoundedMpmcQueue&) = delete;

  std::size_t capacity() const { return capacity_; }

  // Moves from `value` only on success; returns false when the queue is full.
  bool try_push(T& value) {
    std::size_t pos = enqueue_pos_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos % cell_count_];
      const std::size_t seq = cell.sequence.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
      if (diff == 0 && cell_count_ != capacity_ &&
          pos - dequeue_pos_.load(std::memory_order_acquire) >= capacity_) {
        return false;  // logically full (capacity below kMinCells)
      }
      if (diff == 0) {
        if (enqueue_pos_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          cell.value = std::move(value);
          cell.sequence.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // full
      } else {
        pos = enqueue_pos_.load(std::memory_order_relaxed);
      }
    }
  }

  bool try_pop(T& out) {
    std::size_t pos = dequeue_pos_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos % cell_count_];
      const std::size_t seq = cell.sequence.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos + 1);
      if (diff == 0) {
        if (dequeue_pos_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          out = std::move(cell.value);
          cell.sequence.store(pos + cell_count_, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // empty
      } else {
        pos = dequeue_pos_.load(std::memory_order_relaxed);
      }
    }
  }

  // Approximate when other threads are active; exact when quiescent.
  std::size_t size_approx() const {
    const std::size_t e = enqueue_pos_.load(std::memory_order_acquire);
    const std::size_t d = dequeue_pos_.load(std::memory_order_acquire);
    return e > d ? e - d : 0;
  }

 private:
  struct Cell {
    std::atomic<std::size_t> sequence{0};
    T value{};
  };
  // Producer and consumer positions on separate cache lines so they do not false-share.
  static constexpr std::size_t kCacheLine = 64;
  // With one cell, "full for the consumer at p" (seq == p + 1) is the same as "free for the
  // producer at p + 1", so the design needs two cells; a capacity of 1 is then enforced by count.
  static constexpr std::size_t kMinCells = 2;
  const std::size_t capacity_;
  const std::size_t cell_count_;
  std::unique_ptr<Cell[]> cells_;
  alignas(kCacheLine) std::atomic<std::size_t> enqueue_pos_{0};
  alignas(kCacheLine) std::atomic<std::size_t> dequeue_pos_{0};
};

}  // namespace deckloc::app
