#pragma once
// A pool of preallocated objects (image pairs, lidar scans) handed out as move-only handles that
// return their slot on destruction. Like F Prime's BufferManager, an exhausted pool returns an
// empty handle instead of allocating. Handles may be released from any thread.
#include <cstdint>
#include <functional>
#include <vector>

#include "firmware_app/runtime/bounded_mpmc_queue.hpp"

namespace deckloc::app {

template <typename T>
class FixedPool {
 public:
  class Handle {
   public:
    Handle() = default;
    Handle(Handle&& o) noexcept : pool_(o.pool_), index_(o.index_) { o.pool_ = nullptr; }
    Handle& operator=(Handle&& o) noexcept {
      if (this != &o) {
        reset();
        pool_ = o.pool_;
        index_ = o.index_;
        o.pool_ = nullptr;
      }
      return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }

    explicit operator bool() const { return pool_ != nullptr; }
    T& operator*() const { return pool_->slots_[index_]; }
    T* operator->() const { return &pool_->slots_[index_]; }
    void reset() {
      if (pool_ != nullptr) pool_->release(index_);
      pool_ = nullptr;
    }

   private:
    friend class FixedPool;
    Handle(FixedPool* pool, std::uint32_t index) : pool_(pool), index_(index) {}
    FixedPool* pool_ = nullptr;
    std::uint32_t index_ = 0;
  };

  // `prepare` runs once per slot at construction to allocate its storage (e.g. reserve()).
  FixedPool(std::size_t count, const std::function<void(T&)>& prepare)
      : slots_(count), free_(count) {
    for (std::uint32_t i = 0; i < count; ++i) {
      prepare(slots_[i]);
      free_.try_push(i);
    }
  }
  FixedPool(const FixedPool&) = delete;
  FixedPool& operator=(const FixedPool&) = delete;

  std::size_t capacity() const { return slots_.size(); }
  std::size_t available_approx() const { return free_.size_approx(); }

  Handle try_acquire() {
    std::uint32_t index = 0;
    if (!free_.try_pop(index)) return Handle{};
    return Handle(this, index);
  }

 private:
  void release(std::uint32_t index) { free_.try_push(index); }

  std::vector<T> slots_;
  BoundedMpmcQueue<std::uint32_t> free_;
};

}  // namespace deckloc::app
