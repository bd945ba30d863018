#pragma once
// SocketCAN backend of hal::CanBus: a CAN_RAW socket bound to one named interface (can0, vcan0),
// non-blocking. Receive filters come from the config; the kernel stamps every received frame
// (SO_TIMESTAMPNS, converted to the monotonic clock); error frames (bus-off, controller problems,
// tx timeouts, ...) are counted and described in error(), never handed out as data. A write the
// kernel cannot take (ENOBUFS / EAGAIN) or one made while the interface is down waits in a
// fixed-size priority queue until its deadline; drops are counted. When the interface goes down
// or disappears the socket is closed and reopened every reconnect interval until it is back.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/socketcan_tx_queue.hpp"
#include "hal/devices.hpp"

namespace deckloc::drivers {

struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // a frame passes when (frame.id & mask) == (id & mask)
};

struct SocketCanConfig {
  std::string interface = "can0";
  bool fd = false;                           // enable CAN FD frames (CAN_RAW_FD_FRAMES)
  std::vector<CanFilter> filters;            // empty: receive every frame
  std::size_t tx_queue_capacity = 64;        // frames waiting for the kernel
  TimeNs tx_deadline_ns = 50 * kNsPerMillisecond;          // a queued frame older than this is dropped
  TimeNs reconnect_interval_ns = 500 * kNsPerMillisecond;  // between reopen attempts while down
};

struct CanBusCounters {
  std::uint64_t tx_frames = 0;          // accepted by the kernel
  std::uint64_t tx_queued = 0;          // had to wait in the transmit queue
  std::uint64_t tx_expired = 0;         // dropped: deadline passed in the queue
  std::uint64_t tx_overflow = 0;        // dropped: transmit queue full
  std::uint64_t tx_failed = 0;          // dropped: the kernel refused the frame (other errors)
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_kernel_drops = 0;    // socket receive buffer overflows (SO_RXQ_OVFL)
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0, controller_problems = 0, tx_timeouts = 0, protocol_errors = 0;
  std::uint64_t link_down_events = 0, reconnects = 0;
  bool open = false;
  std::uint64_t tx_dropped() const { return tx_expired + tx_overflow + tx_failed; }
};

class SocketCanBus final : public hal::CanBus {
 public:
  explicit SocketCanBus(SocketCanConfig config);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Opens and binds the socket. False (with error() saying why: no such interface, no AF_CAN in
  // this kernel, permissions) when it cannot; send/receive/service keep retrying at the reconnect
  // interval.
  bool open();
  bool is_open() const { return fd_ >= 0; }

  // kOk: handed to the kernel. kWouldBlock: queued (kernel busy or interface down). kError: dropped
  // (queue full and the frame the least important, or refused); error() says why.
  hal::CanStatus send(const hal::CanFrame& frame) override;
  // kOk: a data frame. kNoFrame: nothing waiting (error frames are consumed and counted).
  // kError: the socket failed; error() says why, and it is reopened later.
  hal::CanStatus receive(hal::CanFrame& frame) override;
  // Expires and retries queued frames, and reopens a lost socket when due. Call every cycle.
  void service() override;
  std::uint64_t tx_dropped() const override { return counters_.tx_dropped(); }

  const std::string& error() const override { return error_; }
  const CanBusCounters& counters() const { return counters_; }
  std::size_t tx_queue_size() const { return queue_.size(); }
  const SocketCanConfig& config() const { return config_; }

 private:
  enum class WriteResult { kSent, kBusy, kDown, kFailed };
  WriteResult write_frame(const hal::CanFrame& frame);
  void flush_queue(TimeNs now);
  void link_lost(const std::string& why);
  void close_socket();
  void note_error_frame(const void* frame);

  SocketCanConfig config_;
  int fd_ = -1;
  CanTxQueue queue_;
  CanBusCounters counters_;
  std::string error_;
  TimeNs next_reconnect_ = 0;
  bool was_open_ = false;
};

// The monotonic clock in ns (the service's time base).
TimeNs monotonic_now_ns();

}  // namespace deckloc::drivers
