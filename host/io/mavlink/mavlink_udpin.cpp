// "udpin:IP:PORT": a UDP socket listening on IP:PORT that answers whoever sent last.
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>

#include "mavlink/transport_specs.hpp"
#include "uav/error.hpp"

namespace uav::detail {

namespace {

class UdpInLink : public MavlinkTransport {
 public:
  explicit UdpInLink(const std::string& spec) : spec_(spec) {
    const SpecParts p = split_spec(spec, "udpin", kUdpinForm);
    const int port = spec_number(spec, p.tail, "port", 1, 65535, kUdpinForm);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    hints.ai_flags = AI_NUMERICSERV | AI_PASSIVE | AI_NUMERICHOST;
    addrinfo* found = nullptr;
    const int rc = ::getaddrinfo(p.head.c_str(), std::to_string(port).c_str(), &hints, &found);
    if (rc != 0 || !found)
      throw Error(ErrorCode::InvalidArgument,
                  "mavlink endpoint '" + spec + "': '" + p.head + "' is not a local IP address (" +
                      ::gai_strerror(rc) + "; expected " + kUdpinForm + ")");
    fd_ = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol);
    int err = errno;
    if (fd_ >= 0 && ::bind(fd_, found->ai_addr, found->ai_addrlen) != 0) {
      err = errno;
      ::close(fd_);
      fd_ = -1;
    }
    ::freeaddrinfo(found);
    if (fd_ < 0)
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec + "': cannot listen on " + p.head +
                                     ":" + std::to_string(port) + " (" + std::strerror(err) +
                                     (err == EADDRINUSE ? ": another program uses this port" : "") +
                                     ")");
  }
  ~UdpInLink() override { ::close(fd_); }

  void write(const MavlinkFrame& frame) override {
    sockaddr_storage peer{};
    socklen_t len = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      peer = peer_;
      len = peer_len_;
    }
    if (len == 0)
      throw Error(ErrorCode::Io,
                  "mavlink endpoint '" + spec_ + "': no peer yet (nothing received)");
    ssize_t n = -1;
    do {
      n = ::sendto(fd_, frame.data(), frame.size(), MSG_DONTWAIT,
                   reinterpret_cast<const sockaddr*>(&peer), len);
    } while (n < 0 && errno == EINTR);
    if (n != static_cast<ssize_t>(frame.size()))
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec_ + "': sendto failed (" +
                                     std::strerror(n < 0 ? errno : EMSGSIZE) + ")");
  }

  std::vector<std::uint8_t> read(int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) != 1) return {};
    std::vector<std::uint8_t> buf(65536);
    sockaddr_storage from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) return {};
    buf.resize(static_cast<std::size_t>(n));
    std::lock_guard<std::mutex> lock(mutex_);
    peer_ = from;
    peer_len_ = len;
    return buf;
  }

  bool datagrams() const override { return true; }
  std::string describe() const override { return spec_; }

 private:
  std::string spec_;
  int fd_ = -1;
  std::mutex mutex_;
  sockaddr_storage peer_{};
  socklen_t peer_len_ = 0;
};

}  // namespace

std::unique_ptr<MavlinkTransport> open_udpin(const std::string& spec) {
  return std::make_unique<UdpInLink>(spec);
}

}  // namespace uav::detail
