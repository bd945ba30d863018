// The queues and pools between tasks: fixed capacity, drop-oldest when full, never blocking the
// producer, and pool slots always coming back.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "firmware_app/runtime/drop_oldest_queue.hpp"
#include "firmware_app/runtime/fixed_pool.hpp"

namespace deckloc::app {
namespace {

TEST(RuntimeQueue, KeepsTheNewestEntriesWhenFull) {
  DropOldestQueue<int> q("test", 4);
  for (int i = 0; i < 7; ++i) q.push(i);
  const QueueCounters c = q.counters();
  EXPECT_EQ(c.pushed, 7u);
  EXPECT_EQ(c.dropped, 3u);
  EXPECT_EQ(c.capacity, 4u);
  EXPECT_LE(c.high_water, 4u);
  std::vector<int> got;
  int v = 0;
  while (q.pop(v)) got.push_back(v);
  EXPECT_EQ(got, (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(q.counters().popped, 4u);
}

TEST(RuntimeQueue, PushReportsHowManyItDropped) {
  DropOldestQueue<int> q("test", 1);
  EXPECT_EQ(q.push(1), 0u);
  EXPECT_EQ(q.push(2), 1u);
  int v = 0;
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 2);
  EXPECT_FALSE(q.pop(v));
}

// A fast producer and a slow consumer on two threads: the producer never blocks, the consumer
// sees entries in order, every entry is accounted for (popped, dropped or still queued), and the
// queue never holds more than its capacity.
TEST(RuntimeQueue, TwoThreadsAccountForEveryEntry) {
  constexpr std::size_t kCapacity = 8;
  constexpr std::uint64_t kCount = 200000;
  DropOldestQueue<std::uint64_t> q("test", kCapacity);
  std::atomic<bool> done{false};
  std::vector<std::uint64_t> seen;
  seen.reserve(kCount);
  std::thread consumer([&] {
    std::uint64_t v = 0;
    std::uint64_t spins = 0;
    while (!done.load() || q.size_approx() > 0) {
      if (q.pop(v)) {
        seen.push_back(v);
        if (++spins % 64 == 0) std::this_thread::yield();  // slower than the producer
      }
    }
  });
  for (std::uint64_t i = 0; i < kCount; ++i) q.push(i);
  done.store(true);
  consumer.join();
  std::uint64_t v = 0;
  while (q.pop(v)) seen.push_back(v);

  const QueueCounters c = q.counters();
  EXPECT_EQ(c.pushed, kCount);
  EXPECT_EQ(c.popped, seen.size());
  EXPECT_EQ(c.popped + c.dropped, kCount);
  EXPECT_LE(c.high_water, kCapacity);
  for (std::size_t i = 1; i < seen.size(); ++i) ASSERT_LT(seen[i - 1], seen[i]) << "at " << i;
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), kCount - 1);  // the newest entry is never the one dropped
}

TEST(RuntimeQueue, NeverBlocksTheProducerWithNoConsumer) {
  DropOldestQueue<int> q("test", 3);
  for (int i = 0; i < 100000; ++i) q.push(i);  // would hang if push waited for room
  EXPECT_EQ(q.counters().dropped, 100000u - 3u);
}

TEST(RuntimePool, ExhaustsAndReturnsSlots) {
  int prepared = 0;
  FixedPool<std::vector<int>> pool(3, [&](std::vector<int>& v) {
    v.reserve(16);
    ++prepared;
  });
  EXPECT_EQ(prepared, 3);
  auto a = pool.try_acquire();
  auto b = pool.try_acquire();
  auto c = pool.try_acquire();
  ASSERT_TRUE(a && b && c);
  EXPECT_GE(a->capacity(), 16u);
  EXPECT_FALSE(pool.try_acquire());  // empty handle, no allocation
  b.reset();
  auto d = pool.try_acquire();
  EXPECT_TRUE(d);
}

TEST(RuntimePool, DroppedQueueEntriesGiveTheirSlotsBack) {
  using Pool = FixedPool<int>;
  Pool pool(4, [](int& x) { x = 0; });
  struct Msg {
    Pool::Handle h;
  };
  DropOldestQueue<Msg> q("test", 2);
  for (int i = 0; i < 10; ++i) {
    Pool::Handle h = pool.try_acquire();
    ASSERT_TRUE(h) << "slot leaked at push " << i;
    *h = i;
    q.push(Msg{std::move(h)});
  }
  EXPECT_EQ(pool.available_approx(), 2u);  // two slots held by the queue
  Msg m;
  ASSERT_TRUE(q.pop(m));
  EXPECT_EQ(*m.h, 8);
}

TEST(RuntimePool, SlotsReturnFromAnotherThread) {
  FixedPool<int> pool(2, [](int& x) { x = 0; });
  for (int round = 0; round < 1000; ++round) {
    auto h = pool.try_acquire();
    ASSERT_TRUE(h);
    std::thread t([h = std::move(h)]() mutable { h.reset(); });
    t.join();
  }
  EXPECT_EQ(pool.available_approx(), 2u);
}

}  // namespace
}  // namespace deckloc::app
