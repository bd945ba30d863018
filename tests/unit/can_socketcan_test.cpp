// The SocketCAN backend without a bus: its transmit queue, and what it does where the interface
// (or the whole of AF_CAN, as on a kernel without SocketCAN) is missing. The bus itself is tested
// on a real kernel's vcan (tests/hil, label "hil").
#include <gtest/gtest.h>

#include <thread>

#include "drivers/socketcan_bus.hpp"

namespace deckloc::drivers {
namespace {

hal::CanFrame frame_with_id(std::uint32_t id, std::uint8_t tag = 0) {
  hal::CanFrame f;
  f.id = id;
  f.length = 1;
  f.data[0] = tag;
  return f;
}

TEST(CanTxQueue, LowestIdFirstAndFifoWithinAnId) {
  CanTxQueue q(8);
  EXPECT_TRUE(q.push(frame_with_id(0x120, 1), 100));
  EXPECT_TRUE(q.push(frame_with_id(0x101, 2), 100));
  EXPECT_TRUE(q.push(frame_with_id(0x120, 3), 100));
  EXPECT_TRUE(q.push(frame_with_id(0x100, 4), 100));
  std::vector<int> tags;
  while (const hal::CanFrame* f = q.front()) {
    tags.push_back(f->data[0]);
    q.pop();
  }
  EXPECT_EQ(tags, (std::vector<int>{4, 2, 1, 3}));
}

TEST(CanTxQueue, FullQueueDropsTheLeastImportantFrame) {
  CanTxQueue q(2);
  EXPECT_TRUE(q.push(frame_with_id(0x110), 100));
  EXPECT_TRUE(q.push(frame_with_id(0x120), 100));
  EXPECT_FALSE(q.push(frame_with_id(0x200), 100));  // least important: not taken
  EXPECT_FALSE(q.push(frame_with_id(0x100), 100));  // taken; 0x120 goes
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.front()->id, 0x100u);
  q.pop();
  EXPECT_EQ(q.front()->id, 0x110u);
}

TEST(CanTxQueue, FramesExpireAtTheirDeadline) {
  CanTxQueue q(4);
  q.push(frame_with_id(0x100), 10);
  q.push(frame_with_id(0x101), 20);
  EXPECT_EQ(q.expire(10), 0u);
  EXPECT_EQ(q.expire(15), 1u);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.front()->id, 0x101u);
}

TEST(SocketCanBus, MissingInterfaceOrKernelSupportIsAClearErrorNotACrash) {
  SocketCanConfig cfg;
  cfg.interface = "dlnx0";  // no such interface anywhere
  cfg.tx_deadline_ns = 1;   // queued frames expire at once
  cfg.tx_queue_capacity = 4;
  SocketCanBus bus(cfg);
  EXPECT_FALSE(bus.open());
  const std::string& e = bus.error();
  EXPECT_NE(e.find("dlnx0"), std::string::npos) << e;
  const bool no_af_can = e.find("no SocketCAN") != std::string::npos;
  const bool no_interface = e.find("no such interface") != std::string::npos;
  EXPECT_TRUE(no_af_can || no_interface) << e;
  // Frames sent meanwhile wait (the interface may come up), then expire and are counted.
  EXPECT_EQ(bus.send(frame_with_id(0x100)), hal::CanStatus::kWouldBlock);
  EXPECT_EQ(bus.tx_queue_size(), 1u);
  std::this_thread::sleep_for(std::chrono::microseconds(50));
  bus.service();
  EXPECT_EQ(bus.tx_queue_size(), 0u);
  EXPECT_EQ(bus.counters().tx_expired, 1u);
  hal::CanFrame f;
  EXPECT_EQ(bus.receive(f), hal::CanStatus::kNoFrame);
}

TEST(SocketCanBus, OverlongInterfaceNameIsRefused) {
  SocketCanConfig cfg;
  cfg.interface = "an_interface_name_too_long";
  SocketCanBus bus(cfg);
  EXPECT_FALSE(bus.open());
  EXPECT_NE(bus.error().find("1-15 characters"), std::string::npos) << bus.error();
}

}  // namespace
}  // namespace deckloc::drivers
