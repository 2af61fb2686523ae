// MavlinkUdpSink: "udp:HOST:PORT" parsing, resolution, one datagram per frame, and the
// datagrams that come back; the spec splitting shared by every link kind.
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mavlink/transport_specs.hpp"
#include "uav/error.hpp"
#include "uav/mavlink_sink.hpp"

namespace uav {

namespace detail {

namespace {

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why, const char* form) {
  throw Error(ErrorCode::InvalidArgument,
              "mavlink endpoint '" + spec + "': " + why + " (expected " + form + ")");
}

}  // namespace

SpecParts split_spec(const std::string& spec, const std::string& scheme, const char* form) {
  const std::string prefix = scheme + ":";
  if (spec.compare(0, prefix.size(), prefix) != 0)
    bad_spec(spec, "must start with " + prefix, form);
  const std::string rest = spec.substr(prefix.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) bad_spec(spec, "no port", form);
  SpecParts p{rest.substr(0, colon), rest.substr(colon + 1)};
  if (p.head.size() >= 2 && p.head.front() == '[' && p.head.back() == ']')
    p.head = p.head.substr(1, p.head.size() - 2);
  if (p.head.empty()) bad_spec(spec, scheme == "serial" ? "no device" : "no host", form);
  return p;
}

int spec_number(const std::string& spec, const std::string& tail, const char* what, int lo, int hi,
                const char* form) {
  if (tail.empty() || tail.size() > 7 || tail.find_first_not_of("0123456789") != std::string::npos)
    bad_spec(spec, std::string(what) + " '" + tail + "' is not a number", form);
  const int v = std::stoi(tail);
  if (v < lo || v > hi)
    bad_spec(spec,
             std::string(what) + " " + tail + " is outside " + std::to_string(lo) + ".." +
                 std::to_string(hi),
             form);
  return v;
}

}  // namespace detail

UdpEndpoint MavlinkUdpSink::parse_spec(const std::string& spec) {
  const detail::SpecParts p = detail::split_spec(spec, "udp", detail::kUdpForm);
  return {p.head, detail::spec_number(spec, p.tail, "port", 1, 65535, detail::kUdpForm)};
}

MavlinkUdpSink::MavlinkUdpSink(const std::string& spec) : spec_(spec) {
  const UdpEndpoint ep = parse_spec(spec);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(ep.host.c_str(), std::to_string(ep.port).c_str(), &hints, &found);
  if (rc != 0 || !found)
    throw Error(ErrorCode::InvalidArgument, "mavlink endpoint '" + spec + "': cannot resolve '" +
                                                ep.host + "' (" + ::gai_strerror(rc) + ")");
  fd_ = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol);
  const int err = errno;
  const auto* a = reinterpret_cast<const unsigned char*>(found->ai_addr);
  addr_.assign(a, a + found->ai_addrlen);
  ::freeaddrinfo(found);
  if (fd_ < 0)
    throw Error(ErrorCode::Io, "mavlink endpoint '" + spec + "': cannot create a UDP socket (" +
                                   std::strerror(err) + ")");
}

MavlinkUdpSink::~MavlinkUdpSink() {
  if (fd_ >= 0) ::close(fd_);
}

void MavlinkUdpSink::write(const MavlinkFrame& frame) {
  ssize_t n = -1;
  do {
    n = ::sendto(fd_, frame.data(), frame.size(), MSG_DONTWAIT,
                 reinterpret_cast<const sockaddr*>(addr_.data()),
                 static_cast<socklen_t>(addr_.size()));
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(frame.size()))
    throw Error(ErrorCode::Io, "mavlink endpoint '" + spec_ + "': sendto failed (" +
                                   std::strerror(n < 0 ? errno : EMSGSIZE) + ")");
}

std::vector<std::uint8_t> MavlinkUdpSink::read(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) != 1) return {};
  std::vector<std::uint8_t> buf(65536);
  const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
  // ECONNREFUSED: an ICMP "port unreachable" for an earlier datagram (nobody listens yet).
  buf.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  return buf;
}

}  // namespace uav
