// "serial:DEVICE:BAUD": a raw 8N1 termios port (no flow control) for an autopilot TELEM port.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mavlink/transport_specs.hpp"
#include "uav/error.hpp"

namespace uav::detail {

unsigned serial_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return 0;
  }
}

namespace {

constexpr int kWriteWaitMs = 50;  // a full output buffer: wait this long, then count a failure

class SerialLink : public MavlinkTransport {
 public:
  explicit SerialLink(const std::string& spec) : spec_(spec) {
    const SpecParts p = split_spec(spec, "serial", kSerialForm);
    const int baud = spec_number(spec, p.tail, "baud rate", 1, 4000000, kSerialForm);
    const speed_t speed = serial_speed(baud);
    if (speed == 0)
      throw Error(ErrorCode::InvalidArgument, "mavlink endpoint '" + spec + "': baud rate " +
                                                  p.tail + " is not supported (expected " +
                                                  kSerialForm + "; 57600, 115200, 921600, ...)");
    fd_ = ::open(p.head.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec + "': cannot open " + p.head + " (" +
                                     std::strerror(errno) + ")");
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
      const int err = errno;
      ::close(fd_);
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec + "': " + p.head +
                                     " is not a serial device (" + std::strerror(err) + ")");
    }
    ::cfmakeraw(&t);
    t.c_cflag &= ~(PARENB | CSTOPB | CSIZE | CRTSCTS);
    t.c_cflag |= CS8 | CLOCAL | CREAD;
    t.c_iflag &= ~(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
        ::tcsetattr(fd_, TCSANOW, &t) != 0) {
      const int err = errno;
      ::close(fd_);
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec + "': cannot set " + p.head + " to " +
                                     p.tail + " baud 8N1 (" + std::strerror(err) + ")");
    }
    ::tcflush(fd_, TCIOFLUSH);
  }
  ~SerialLink() override { ::close(fd_); }

  void write(const MavlinkFrame& frame) override {
    std::size_t done = 0;
    while (done < frame.size()) {
      const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      pollfd p{fd_, POLLOUT, 0};
      if (n < 0 && errno == EAGAIN && ::poll(&p, 1, kWriteWaitMs) == 1) continue;
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec_ + "': write failed (" +
                                     std::strerror(n < 0 ? errno : EIO) + ")");
    }
  }

  std::vector<std::uint8_t> read(int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, timeout_ms);
    if (rc == 1 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) && !(p.revents & POLLIN))
      throw Error(ErrorCode::Io, "mavlink endpoint '" + spec_ + "': the device went away");
    if (rc != 1) return {};
    std::vector<std::uint8_t> buf(4096);
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n < 0 && errno != EAGAIN && errno != EINTR)
      throw Error(ErrorCode::Io,
                  "mavlink endpoint '" + spec_ + "': read failed (" + std::strerror(errno) + ")");
    buf.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return buf;
  }

  bool datagrams() const override { return false; }
  std::string describe() const override { return spec_; }

 private:
  std::string spec_;
  int fd_ = -1;
};

}  // namespace

std::unique_ptr<MavlinkTransport> open_serial(const std::string& spec) {
  return std::make_unique<SerialLink>(spec);
}

}  // namespace uav::detail
