// A UDP socket bound to a free port on 127.0.0.1, for the MAVLink link tests.
#pragma once
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace uav::testkit {

/// Owns a UDP socket bound to 127.0.0.1 on a port the kernel picks (fd() < 0 when it failed).
class UdpLoopback {
 public:
  UdpLoopback() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      close();
      return;
    }
    port_ = ntohs(a.sin_port);
  }
  ~UdpLoopback() { close(); }
  UdpLoopback(const UdpLoopback&) = delete;
  UdpLoopback& operator=(const UdpLoopback&) = delete;
  int fd() const { return fd_; }
  int port() const { return port_; }
  /// Releases the port (for a link under test to bind it).
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1, port_ = 0;
};

}  // namespace uav::testkit
