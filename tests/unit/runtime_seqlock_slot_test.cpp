// The seqlock slot that hands the calibration's extrinsic to fusion: a reader never sees a torn
// value, versions only rise, and the last value published is the one read.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "firmware_app/runtime/pipeline_messages.hpp"
#include "firmware_app/runtime/seqlock_slot.hpp"

namespace deckloc::app {
namespace {

// Every field derived from one counter k: a value mixing two writes has fields from two k.
CalibrationHandoff handoff_of(std::uint64_t k) {
  CalibrationHandoff h;
  h.stamp = static_cast<TimeNs>(k);
  const auto d = static_cast<double>(k);
  h.T_camera_lidar.translation = {d, d + 1.0, d + 2.0};
  h.T_camera_lidar.quaternion_xyzw = {d + 3.0, d + 4.0, d + 5.0, d + 6.0};
  for (std::size_t i = 0; i < h.covariance.size(); ++i) h.covariance[i] = d + 7.0 + static_cast<double>(i);
  h.status = static_cast<CalibrationStatus>(k % 4);
  return h;
}

bool consistent(const CalibrationHandoff& h) {
  const auto k = static_cast<std::uint64_t>(h.stamp);
  const CalibrationHandoff want = handoff_of(k);
  return h.T_camera_lidar.translation == want.T_camera_lidar.translation &&
         h.T_camera_lidar.quaternion_xyzw == want.T_camera_lidar.quaternion_xyzw && h.covariance == want.covariance &&
         h.status == want.status;
}

TEST(SeqlockSlot, EmptyUntilTheFirstPublishThenReturnsTheLatest) {
  SeqlockSlot<CalibrationHandoff> slot;
  CalibrationHandoff out = handoff_of(99);
  EXPECT_EQ(slot.version(), 0u);
  EXPECT_EQ(slot.read(out), 0u);
  EXPECT_EQ(out.stamp, 99);  // untouched
  slot.publish(handoff_of(5));
  slot.publish(handoff_of(6));
  EXPECT_EQ(slot.version(), 2u);
  EXPECT_EQ(slot.read(out), 2u);
  EXPECT_EQ(out.stamp, 6);
  EXPECT_TRUE(consistent(out));
}

// One writer publishing as fast as it can, one reader reading as fast as it can: every value read
// is whole, its version matches its content, and versions never go back. The writer starts once
// the reader runs and goes on until the reader has seen many versions: on a loaded machine the
// writer's first 200000 publishes once finished before the reader was scheduled at all.
TEST(SeqlockSlot, NoTornReadsUnderAWriterHammeringIt) {
  SeqlockSlot<CalibrationHandoff> slot;
  constexpr std::uint64_t kMinWrites = 200000, kMaxWrites = 200000000, kMinDistinct = 50;
  std::atomic<bool> reader_running{false}, done{false};
  std::atomic<std::uint64_t> distinct{0};
  std::uint64_t reads = 0, torn = 0, backwards = 0, mismatched = 0;
  std::thread reader([&] {
    std::uint64_t last_version = 0;
    CalibrationHandoff h;
    reader_running.store(true, std::memory_order_release);
    while (!done.load(std::memory_order_acquire)) {
      const std::uint64_t v = slot.read(h);
      if (v == 0) continue;
      ++reads;
      if (!consistent(h)) ++torn;
      if (v < last_version) ++backwards;
      if (static_cast<std::uint64_t>(h.stamp) != v) ++mismatched;  // publish k is version k
      if (v != last_version) distinct.fetch_add(1, std::memory_order_relaxed);
      last_version = v;
    }
  });
  while (!reader_running.load(std::memory_order_acquire)) std::this_thread::yield();
  std::uint64_t writes = 0;
  while (writes < kMaxWrites && (writes < kMinWrites || distinct.load(std::memory_order_relaxed) < kMinDistinct)) {
    slot.publish(handoff_of(++writes));
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_GT(reads, 0u);
  EXPECT_GE(distinct.load(), kMinDistinct) << "the reader saw too few values in " << writes
                                           << " writes: the test exercised little overlap";
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(mismatched, 0u);
  CalibrationHandoff last;
  EXPECT_EQ(slot.read(last), writes);
  EXPECT_EQ(static_cast<std::uint64_t>(last.stamp), writes);
}

}  // namespace
}  // namespace deckloc::app
