#include "drivers/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace deckloc::drivers {
namespace {

TimeNs clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

std::string errno_text(int e) { return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")"; }

bool is_link_error(int e) { return e == ENETDOWN || e == ENXIO || e == ENODEV || e == ENETUNREACH; }

}  // namespace

TimeNs monotonic_now_ns() { return clock_ns(CLOCK_MONOTONIC); }

SocketCanBus::SocketCanBus(SocketCanConfig config)
    : config_(std::move(config)), queue_(config_.tx_queue_capacity) {}

SocketCanBus::~SocketCanBus() { close_socket(); }

void SocketCanBus::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  counters_.open = false;
}

bool SocketCanBus::open() {
  close_socket();
  next_reconnect_ = monotonic_now_ns() + config_.reconnect_interval_ns;
  const std::string where = "SocketCAN " + config_.interface + ": ";
  if (config_.interface.empty() || config_.interface.size() >= IFNAMSIZ) {
    error_ = where + "interface name must be 1-" + std::to_string(IFNAMSIZ - 1) + " characters";
    return false;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    error_ = where + "cannot open a CAN_RAW socket: " + errno_text(e) +
             (e == EAFNOSUPPORT || e == EPROTONOSUPPORT
                  ? "; this kernel has no SocketCAN (AF_CAN / can-raw): load the can and can_raw modules or "
                    "run on a kernel built with them"
                  : "");
    return false;
  }
  auto fail = [&](const std::string& what) {
    error_ = where + what;
    ::close(fd);
    return false;
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, config_.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail("no such interface: " + errno_text(errno));
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) return fail("cannot read interface flags: " + errno_text(errno));
  if ((ifr.ifr_flags & IFF_UP) == 0) return fail("interface is down");

  // Error frames: everything the controller reports that bears on our traffic.
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT |
                                  CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                  CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
    return fail("cannot enable error frames: " + errno_text(errno));
  }
  std::vector<can_filter> filters;
  for (const CanFilter& f : config_.filters) filters.push_back({f.id, f.mask});
  if (!filters.empty() && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                                       static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    return fail("cannot set receive filters: " + errno_text(errno));
  }
  const int on = 1;
  if (config_.fd && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
    return fail("CAN FD requested (can.fd) but refused: " + errno_text(errno));
  }
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) {
    return fail("cannot enable kernel receive timestamps: " + errno_text(errno));
  }
  // Best effort: the kernel then tells us how many frames the receive buffer dropped.
  ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("cannot bind: " + errno_text(errno));
  fd_ = fd;
  counters_.open = true;
  if (was_open_) ++counters_.reconnects;
  was_open_ = true;
  error_.clear();
  return true;
}

void SocketCanBus::link_lost(const std::string& why) {
  if (fd_ >= 0) ++counters_.link_down_events;
  error_ = "SocketCAN " + config_.interface + ": " + why + "; reconnecting";
  close_socket();
  next_reconnect_ = monotonic_now_ns() + config_.reconnect_interval_ns;
}

SocketCanBus::WriteResult SocketCanBus::write_frame(const hal::CanFrame& frame) {
  if (fd_ < 0) return WriteResult::kDown;
  canfd_frame out{};
  out.can_id = frame.id & (frame.extended_id ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.extended_id) out.can_id |= CAN_EFF_FLAG;
  const std::size_t max_len = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  if (frame.length > max_len || (frame.fd && !config_.fd)) {
    error_ = "SocketCAN " + config_.interface + ": frame 0x" + std::to_string(frame.id) + " of " +
             std::to_string(frame.length) + " bytes does not fit a " + (config_.fd ? "CAN FD" : "classic") + " frame";
    return WriteResult::kFailed;
  }
  out.len = frame.length;
  std::memcpy(out.data, frame.data.data(), frame.length);
  const std::size_t size = frame.fd ? sizeof(canfd_frame) : sizeof(can_frame);
  const ssize_t n = ::write(fd_, &out, size);
  if (n == static_cast<ssize_t>(size)) return WriteResult::kSent;
  const int e = n < 0 ? errno : EIO;
  if (e == ENOBUFS || e == EAGAIN) return WriteResult::kBusy;
  if (is_link_error(e)) {
    link_lost("interface went down: " + errno_text(e));
    return WriteResult::kDown;
  }
  error_ = "SocketCAN " + config_.interface + ": write failed: " + errno_text(e);
  return WriteResult::kFailed;
}

hal::CanStatus SocketCanBus::send(const hal::CanFrame& frame) {
  const TimeNs now = monotonic_now_ns();
  flush_queue(now);
  // Frames already waiting go first, or a lower-priority one could overtake them.
  if (queue_.empty()) {
    switch (write_frame(frame)) {
      case WriteResult::kSent:
        ++counters_.tx_frames;
        return hal::CanStatus::kOk;
      case WriteResult::kFailed:
        ++counters_.tx_failed;
        return hal::CanStatus::kError;
      case WriteResult::kBusy:
      case WriteResult::kDown:
        break;
    }
  }
  ++counters_.tx_queued;
  if (!queue_.push(frame, now + config_.tx_deadline_ns)) {
    ++counters_.tx_overflow;
    error_ = "SocketCAN " + config_.interface + ": transmit queue full (" + std::to_string(queue_.capacity()) +
             " frames), lowest-priority frame dropped";
    return hal::CanStatus::kError;
  }
  return hal::CanStatus::kWouldBlock;
}

void SocketCanBus::flush_queue(TimeNs now) {
  counters_.tx_expired += queue_.expire(now);
  while (const hal::CanFrame* f = queue_.front()) {
    const WriteResult r = write_frame(*f);
    if (r == WriteResult::kBusy || r == WriteResult::kDown) return;
    if (r == WriteResult::kSent) ++counters_.tx_frames;
    if (r == WriteResult::kFailed) ++counters_.tx_failed;
    queue_.pop();
  }
}

void SocketCanBus::service() {
  const TimeNs now = monotonic_now_ns();
  if (fd_ < 0 && now >= next_reconnect_) open();
  flush_queue(now);
}

void SocketCanBus::note_error_frame(const void* raw) {
  const auto* f = static_cast<const can_frame*>(raw);
  ++counters_.error_frames;
  std::string what;
  if (f->can_id & CAN_ERR_BUSOFF) ++counters_.bus_off, what += " bus-off";
  if (f->can_id & CAN_ERR_CRTL) ++counters_.controller_problems, what += " controller problem";
  if (f->can_id & CAN_ERR_TX_TIMEOUT) ++counters_.tx_timeouts, what += " tx timeout";
  if (f->can_id & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) ++counters_.protocol_errors, what += " protocol error";
  if (f->can_id & CAN_ERR_ACK) what += " no ack";
  if (f->can_id & CAN_ERR_RESTARTED) what += " controller restarted";
  if (what.empty()) what = " class 0x" + std::to_string(f->can_id & CAN_ERR_MASK);
  error_ = "SocketCAN " + config_.interface + ": error frame:" + what;
}

hal::CanStatus SocketCanBus::receive(hal::CanFrame& frame) {
  if (fd_ < 0) {
    if (monotonic_now_ns() >= next_reconnect_ && !open()) return hal::CanStatus::kNoFrame;
    if (fd_ < 0) return hal::CanStatus::kNoFrame;
  }
  for (;;) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n < 0) {
      const int e = errno;
      if (e == EAGAIN || e == EINTR) return hal::CanStatus::kNoFrame;
      if (is_link_error(e)) {
        link_lost("interface went down: " + errno_text(e));
        return hal::CanStatus::kError;
      }
      error_ = "SocketCAN " + config_.interface + ": read failed: " + errno_text(e);
      return hal::CanStatus::kError;
    }
    TimeNs stamp = monotonic_now_ns();
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        // The kernel stamps in CLOCK_REALTIME; move it to the monotonic time base.
        const TimeNs real = static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
        stamp = real - (clock_ns(CLOCK_REALTIME) - clock_ns(CLOCK_MONOTONIC));
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
        counters_.rx_kernel_drops = dropped;
      }
    }
    if (n != static_cast<ssize_t>(sizeof(can_frame)) && n != static_cast<ssize_t>(sizeof(canfd_frame))) continue;
    if (in.can_id & CAN_ERR_FLAG) {
      note_error_frame(&in);
      continue;
    }
    if (in.can_id & CAN_RTR_FLAG) continue;  // deckloc uses no remote frames
    frame.stamp = stamp;
    frame.extended_id = (in.can_id & CAN_EFF_FLAG) != 0;
    frame.id = in.can_id & (frame.extended_id ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.fd = n == static_cast<ssize_t>(sizeof(canfd_frame));
    frame.length = in.len;
    std::memcpy(frame.data.data(), in.data, in.len);
    ++counters_.rx_frames;
    return hal::CanStatus::kOk;
  }
}

}  // namespace deckloc::drivers
