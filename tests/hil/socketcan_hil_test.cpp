// The SocketCAN backend on a real kernel's CAN stack (vcan). Run by socketcan_hil.sh through
// toolchain/vm_run.sh, which gives the interface in DECKLOC_CAN_IF and runs as root (the tests
// take the interface down and up, and shape its queue with tc).
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "drivers/socketcan_bus.hpp"

namespace deckloc::drivers {
namespace {

std::string interface_name() {
  const char* name = std::getenv("DECKLOC_CAN_IF");
  return name != nullptr ? name : "vcan0";
}

void shell(const std::string& command) {
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

SocketCanConfig config(std::vector<CanFilter> filters = {}) {
  SocketCanConfig c;
  c.interface = interface_name();
  c.filters = std::move(filters);
  c.tx_queue_capacity = 16;
  c.tx_deadline_ns = 30 * kNsPerMillisecond;
  c.reconnect_interval_ns = 50 * kNsPerMillisecond;
  return c;
}

hal::CanFrame frame(std::uint32_t id, std::uint8_t seq) {
  hal::CanFrame f;
  f.id = id;
  f.length = 8;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(seq + i);
  return f;
}

// Receives until `want` data frames arrived or `timeout` passed; services both buses meanwhile.
std::vector<hal::CanFrame> receive_frames(SocketCanBus& rx, std::size_t want, TimeNs timeout,
                                          SocketCanBus* tx = nullptr) {
  std::vector<hal::CanFrame> got;
  const TimeNs end = monotonic_now_ns() + timeout;
  while (got.size() < want && monotonic_now_ns() < end) {
    hal::CanFrame f;
    const hal::CanStatus s = rx.receive(f);
    if (s == hal::CanStatus::kOk) {
      got.push_back(f);
      continue;
    }
    if (tx != nullptr) tx->service();
    rx.service();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return got;
}

TEST(SocketCanHil, RoundTripWithFiltersAndKernelTimestamps) {
  SocketCanBus tx(config());
  SocketCanBus rx(config({{0x100, 0x700}}));  // 0x100-0x1FF only
  ASSERT_TRUE(tx.open()) << tx.error();
  ASSERT_TRUE(rx.open()) << rx.error();
  const TimeNs before = monotonic_now_ns();
  constexpr int kFrames = 50;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(tx.send(frame(0x300, static_cast<std::uint8_t>(i))), hal::CanStatus::kOk) << tx.error();  // filtered out
    ASSERT_EQ(tx.send(frame(0x100 + static_cast<std::uint32_t>(i), static_cast<std::uint8_t>(i))), hal::CanStatus::kOk)
        << tx.error();
  }
  const std::vector<hal::CanFrame> got = receive_frames(rx, kFrames + 1, 2 * kNsPerSecond);
  const TimeNs after = monotonic_now_ns();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const hal::CanFrame& f = got[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.id, 0x100u + static_cast<std::uint32_t>(i));
    EXPECT_EQ(f.length, 8);
    EXPECT_EQ(f.data[7], static_cast<std::uint8_t>(i + 7));
    // The kernel's receive stamp, moved to the monotonic clock, lies within the exchange.
    EXPECT_GE(f.stamp, before - kNsPerMillisecond);
    EXPECT_LE(f.stamp, after + kNsPerMillisecond);
  }
  EXPECT_EQ(tx.counters().tx_frames, 2u * kFrames);
  EXPECT_EQ(rx.counters().rx_frames, static_cast<std::uint64_t>(kFrames));
}

TEST(SocketCanHil, ErrorFramesAreCountedAndDescribed) {
  SocketCanBus rx(config());
  ASSERT_TRUE(rx.open()) << rx.error();
  // A controller would raise these; on vcan another socket injects them.
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(interface_name().c_str()));
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  err.len = CAN_ERR_DLC;
  ASSERT_EQ(::write(s, &err, sizeof err), static_cast<ssize_t>(sizeof err));
  err.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  err.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  ASSERT_EQ(::write(s, &err, sizeof err), static_cast<ssize_t>(sizeof err));
  can_frame data{};
  data.can_id = 0x123;
  data.len = 1;
  ASSERT_EQ(::write(s, &data, sizeof data), static_cast<ssize_t>(sizeof data));
  ::close(s);
  const std::vector<hal::CanFrame> got = receive_frames(rx, 1, 2 * kNsPerSecond);
  ASSERT_EQ(got.size(), 1u);  // the error frames are not data
  EXPECT_EQ(got[0].id, 0x123u);
  EXPECT_EQ(rx.counters().error_frames, 2u);
  EXPECT_EQ(rx.counters().bus_off, 1u);
  EXPECT_EQ(rx.counters().controller_problems, 1u);
  EXPECT_NE(rx.error().find("controller problem"), std::string::npos) << rx.error();
}

TEST(SocketCanHil, FullKernelQueueNeverBlocksAndEveryFrameIsSentOrCounted) {
  const std::string ifname = interface_name();
  // vcan hands frames on at once (its default qdisc is noqueue; txqueuelen alone changes nothing),
  // so a token bucket stands in for a slow bus: ~125 kbit/s with room for four frames.
  shell("ip link set " + ifname + " txqueuelen 4");
  shell("tc qdisc replace dev " + ifname + " root tbf rate 125kbit burst 64 limit 64");
  SocketCanBus tx(config());
  SocketCanBus rx(config());
  ASSERT_TRUE(tx.open()) << tx.error();
  ASSERT_TRUE(rx.open()) << rx.error();
  constexpr int kFrames = 200;
  int would_block = 0, refused = 0;
  for (int i = 0; i < kFrames; ++i) {
    // Two priorities: the queue must keep the important (low id) ones when it overflows.
    const hal::CanStatus s = tx.send(frame(i % 2 == 0 ? 0x100 : 0x400, static_cast<std::uint8_t>(i)));
    would_block += s == hal::CanStatus::kWouldBlock;
    refused += s == hal::CanStatus::kError;
  }
  const std::vector<hal::CanFrame> got = receive_frames(rx, kFrames, kNsPerSecond / 2, &tx);
  shell("tc qdisc del dev " + ifname + " root");
  const CanBusCounters& c = tx.counters();
  std::printf("sent %llu, queued %llu, expired %llu, overflow %llu, received %zu\n",
              static_cast<unsigned long long>(c.tx_frames), static_cast<unsigned long long>(c.tx_queued),
              static_cast<unsigned long long>(c.tx_expired), static_cast<unsigned long long>(c.tx_overflow),
              got.size());
  EXPECT_GT(would_block, 0) << "the kernel never refused a frame: the test did not fill its queue";
  EXPECT_GT(c.tx_queued, 0u);
  EXPECT_GT(c.tx_dropped(), 0u);
  EXPECT_EQ(tx.tx_queue_size(), 0u);
  EXPECT_EQ(c.tx_frames + c.tx_dropped(), static_cast<std::uint64_t>(kFrames));  // none unaccounted
  EXPECT_EQ(got.size(), c.tx_frames);
  EXPECT_EQ(static_cast<std::uint64_t>(refused), c.tx_overflow);
  std::size_t high = 0;
  for (const hal::CanFrame& f : got) high += f.id == 0x100;
  EXPECT_GT(high, got.size() - high) << "the priority queue should favour id 0x100";
}

TEST(SocketCanHil, SurvivesInterfaceDownUpAndRecreation) {
  const std::string ifname = interface_name();
  SocketCanBus tx(config());
  SocketCanBus rx(config());
  ASSERT_TRUE(tx.open()) << tx.error();
  ASSERT_TRUE(rx.open()) << rx.error();
  shell("ip link set " + ifname + " down");
  EXPECT_NE(tx.send(frame(0x100, 1)), hal::CanStatus::kOk);
  EXPECT_EQ(tx.counters().link_down_events, 1u);
  EXPECT_FALSE(tx.is_open());
  EXPECT_NE(tx.error().find("down"), std::string::npos) << tx.error();
  shell("ip link set " + ifname + " up");
  // The frame queued while down goes out after the reconnect if still within its deadline; send
  // fresh ones until they flow again.
  bool flowing = false;
  for (int attempt = 0; attempt < 100 && !flowing; ++attempt) {
    tx.send(frame(0x101, static_cast<std::uint8_t>(attempt)));
    flowing = !receive_frames(rx, 1, 20 * kNsPerMillisecond, &tx).empty();
  }
  EXPECT_TRUE(flowing) << tx.error() << " / " << rx.error();
  EXPECT_GE(tx.counters().reconnects, 1u);

  // Deleted and created again: a new ifindex, so both sockets must be reopened.
  shell("ip link del " + ifname + " && ip link add dev " + ifname + " type vcan && ip link set " + ifname + " up");
  flowing = false;
  for (int attempt = 0; attempt < 200 && !flowing; ++attempt) {
    tx.send(frame(0x102, static_cast<std::uint8_t>(attempt)));
    flowing = !receive_frames(rx, 1, 20 * kNsPerMillisecond, &tx).empty();
  }
  EXPECT_TRUE(flowing) << tx.error() << " / " << rx.error();
}

}  // namespace
}  // namespace deckloc::drivers
