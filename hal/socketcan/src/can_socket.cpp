#include "wbl/hal/socketcan/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

namespace wbl::hal::socketcan {

namespace pf = protocol::frame_flag;

// Space for SCM_TIMESTAMPNS (timespec) + SO_RXQ_OVFL (u32) control messages.
static constexpr std::size_t kCmsgSpace = CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 16;

struct CanSocket::Buffers {
  struct mmsghdr msgs[kRxBatch];
  struct iovec iov[kRxBatch];
  struct canfd_frame frames[kRxBatch];
  alignas(struct cmsghdr) unsigned char cmsg[kRxBatch][kCmsgSpace];
};

void CanSocketConfig::set_iface(const char* name) noexcept {
  iface.fill('\0');
  for (std::size_t i = 0; name != nullptr && name[i] != '\0' && i + 1 < iface.size(); ++i) iface[i] = name[i];
}

bool CanSocketConfig::add_filter(std::uint32_t id) noexcept {
  if (filter_count >= kMaxFilters) return false;
  filter_ids[filter_count++] = id;
  return true;
}

CanSocket::CanSocket() noexcept {
  static_assert(sizeof(Buffers) <= sizeof(buf_storage_), "enlarge buf_storage_");
  buf_ = new (buf_storage_.data()) Buffers{};
}

CanSocket::~CanSocket() { close(); }

void CanSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  fd_enabled_ = false;
}

Status CanSocket::open(const CanSocketConfig& cfg) noexcept {
  close();
  stats_ = TransportStats{};
  last_dropcount_ = 0;
  retries_ = cfg.enobufs_retries;
  retry_wait_us_ = cfg.enobufs_wait_us;
  const auto fail = [this]() {
    last_errno_ = errno;
    close();
    return Status::kIoError;
  };
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail();

  struct ifreq ifr {};
  std::memcpy(ifr.ifr_name, cfg.iface.data(),
              sizeof(ifr.ifr_name) < cfg.iface.size() ? sizeof(ifr.ifr_name) : cfg.iface.size());
  ifr.ifr_name[IFNAMSIZ - 1] = '\0';
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return fail();
  const int ifindex = ifr.ifr_ifindex;

  // Filters: exact IDs. The mask includes EFF and RTR so an SFF filter never matches an EFF/RTR frame (and the
  // kernel fast-paths single-ID filters, can.rst "CAN Filter Usage Optimisation").
  struct can_filter filters[kMaxFilters];
  for (std::size_t i = 0; i < cfg.filter_count && i < kMaxFilters; ++i) {
    filters[i].can_id = cfg.filter_ids[i] & CAN_SFF_MASK;
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (cfg.filter_count > 0) {
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                     static_cast<socklen_t>(sizeof(struct can_filter) * cfg.filter_count)) < 0) {
      return fail();
    }
  } else if (!cfg.receive_all) {
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) return fail();  // send-only (data frames)
  }
  const can_err_mask_t err_mask = cfg.err_mask & CAN_ERR_MASK;
  if (err_mask != 0 && ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return fail();
  }
  const int loopback = cfg.loopback ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof(loopback)) < 0) return fail();
  const int recv_own = cfg.recv_own ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &recv_own, sizeof(recv_own)) < 0) return fail();

  // CAN FD: needs the socket option (ENOPROTOOPT on old kernels -> stay classic) and an interface MTU of 72.
  fd_enabled_ = false;
  if (cfg.want_fd) {
    const int on = 1;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) == 0) {
      struct ifreq mtu_req {};
      std::memcpy(mtu_req.ifr_name, ifr.ifr_name, IFNAMSIZ);
      fd_enabled_ = ::ioctl(fd_, SIOCGIFMTU, &mtu_req) == 0 && mtu_req.ifr_mtu == static_cast<int>(CANFD_MTU);
    } else if (errno != ENOPROTOOPT) {
      return fail();
    }
  }
  const int ts_on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &ts_on, sizeof(ts_on)) < 0) return fail();
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &ts_on, sizeof(ts_on)) < 0) return fail();
  if (cfg.rcvbuf_bytes > 0) {
    // SO_RCVBUFFORCE needs CAP_NET_ADMIN; fall back to SO_RCVBUF (capped by rmem_max), as candump -r does.
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &cfg.rcvbuf_bytes, sizeof(cfg.rcvbuf_bytes)) < 0 &&
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &cfg.rcvbuf_bytes, sizeof(cfg.rcvbuf_bytes)) < 0) {
      return fail();
    }
  }

  struct sockaddr_can addr {};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd_, reinterpret_cast<struct sockaddr*>(&addr), sizeof(addr)) < 0) return fail();

  for (std::size_t i = 0; i < kRxBatch; ++i) {
    buf_->iov[i].iov_base = &buf_->frames[i];
    buf_->iov[i].iov_len = sizeof(struct canfd_frame);
  }
  return Status::kOk;
}

Status CanSocket::send(const protocol::CanFrame& f) noexcept {
  if (fd_ < 0) return Status::kNotInitialized;
  struct canfd_frame out {};
  std::size_t size = CAN_MTU;
  if (f.is_fd()) {
    if (!fd_enabled_ || !protocol::is_valid_fd_len(f.len)) return Status::kInvalidArgument;
    size = CANFD_MTU;
    out.flags = static_cast<std::uint8_t>(((f.flags & pf::kBrs) != 0 ? CANFD_BRS : 0) |
                                          ((f.flags & pf::kEsi) != 0 ? CANFD_ESI : 0));
  } else if (f.len > protocol::kCanCcMaxLen) {
    return Status::kInvalidArgument;
  }
  out.can_id = f.is_extended() ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if ((f.flags & pf::kRtr) != 0 && !f.is_fd()) out.can_id |= CAN_RTR_FLAG;
  if ((f.flags & pf::kError) != 0) out.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;  // error-frame injection (tests)
  out.len = f.len;
  std::memcpy(out.data, f.data.data(), f.len);

  for (unsigned attempt = 0;; ++attempt) {
    const ssize_t w = ::send(fd_, &out, size, MSG_DONTWAIT);
    if (w == static_cast<ssize_t>(size)) {
      ++stats_.tx_frames;
      return Status::kOk;
    }
    const int e = w < 0 ? errno : EIO;
    if ((e == ENOBUFS || e == EAGAIN) && attempt < retries_) {
      // SocketCAN has no blocking back-pressure (ENOBUFS even on blocking sockets); a short bounded pause lets the
      // device queue drain. Worst case per frame: retries * wait.
      ++stats_.tx_retries;
      struct timespec ts {
        0, static_cast<long>(retry_wait_us_) * 1000L
      };
      ::nanosleep(&ts, nullptr);
      continue;
    }
    last_errno_ = e;
    ++stats_.tx_failed;
    return (e == ENOBUFS || e == EAGAIN) ? Status::kBusy : Status::kIoError;
  }
}

Status CanSocket::receive(RxFrame* out, std::size_t cap, std::size_t& n) noexcept {
  n = 0;
  if (fd_ < 0) return Status::kNotInitialized;
  const std::size_t want = cap < kRxBatch ? cap : kRxBatch;
  if (want == 0) return Status::kOk;
  for (std::size_t i = 0; i < want; ++i) {
    struct msghdr& h = buf_->msgs[i].msg_hdr;
    h = msghdr{};
    h.msg_iov = &buf_->iov[i];
    h.msg_iovlen = 1;
    h.msg_control = buf_->cmsg[i];
    h.msg_controllen = kCmsgSpace;
    buf_->msgs[i].msg_len = 0;
  }
  const int got = ::recvmmsg(fd_, buf_->msgs, static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Status::kOk;
    last_errno_ = errno;
    return Status::kIoError;
  }
  for (int i = 0; i < got; ++i) {
    struct msghdr& h = buf_->msgs[i].msg_hdr;
    std::uint64_t ts_ns = 0;
    for (struct cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        struct timespec ts {};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        ts_ns = static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropcount = 0;
        std::memcpy(&dropcount, CMSG_DATA(c), sizeof(dropcount));
        // Cumulative per socket, reported on the next delivered frame: count the increase (Linux can.rst, SO_RXQ_OVFL).
        stats_.rx_dropped += static_cast<std::uint32_t>(dropcount - last_dropcount_);
        last_dropcount_ = dropcount;
      }
    }
    const unsigned len = buf_->msgs[i].msg_len;
    if (len != CAN_MTU && len != CANFD_MTU) {  // paranoid check: partial or unknown frame
      ++stats_.rx_bad_size;
      continue;
    }
    const struct canfd_frame& k = buf_->frames[i];
    RxFrame& r = out[n];
    r.rx_time_ns = ts_ns;
    r.frame = protocol::CanFrame{};
    if ((k.can_id & CAN_ERR_FLAG) != 0) {
      r.frame.id = k.can_id & CAN_ERR_MASK;
      r.frame.flags = pf::kError;
      r.frame.len = 8;
      std::memcpy(r.frame.data.data(), k.data, 8);
      ++stats_.rx_error_frames;
      ++n;
      continue;
    }
    std::uint8_t flags = 0;
    if ((k.can_id & CAN_EFF_FLAG) != 0) flags |= pf::kExtended;
    if ((k.can_id & CAN_RTR_FLAG) != 0) flags |= pf::kRtr;
    if (len == CANFD_MTU) {
      flags |= pf::kFd;
      if ((k.flags & CANFD_BRS) != 0) flags |= pf::kBrs;
      if ((k.flags & CANFD_ESI) != 0) flags |= pf::kEsi;
    }
    const std::uint8_t max_len = len == CANFD_MTU ? protocol::kCanFdMaxLen : protocol::kCanCcMaxLen;
    r.frame.id = k.can_id & ((k.can_id & CAN_EFF_FLAG) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
    r.frame.flags = flags;
    r.frame.len = k.len > max_len ? max_len : k.len;
    std::memcpy(r.frame.data.data(), k.data, r.frame.len);
    ++stats_.rx_frames;
    ++n;
  }
  return Status::kOk;
}

Status CanSocket::wait_readable(std::uint32_t timeout_us) noexcept {
  if (fd_ < 0) return Status::kNotInitialized;
  struct pollfd p {
    fd_, POLLIN, 0
  };
  struct timespec ts {
    static_cast<time_t>(timeout_us / 1'000'000u), static_cast<long>(timeout_us % 1'000'000u) * 1000L
  };
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r > 0) return Status::kOk;
  if (r == 0 || errno == EINTR) return Status::kTimeout;
  last_errno_ = errno;
  return Status::kIoError;
}

}  // namespace wbl::hal::socketcan
