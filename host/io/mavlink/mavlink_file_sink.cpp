// MavlinkFileSink: raw MAVLink frames appended to a file.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "uav/error.hpp"
#include "uav/mavlink_sink.hpp"

namespace uav {

MavlinkFileSink::MavlinkFileSink(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(ErrorCode::Io,
                path + ": cannot open for appending MAVLink frames (" + std::strerror(errno) + ")");
}

MavlinkFileSink::~MavlinkFileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void MavlinkFileSink::write(const MavlinkFrame& frame) {
  std::size_t done = 0;
  while (done < frame.size()) {
    const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw Error(ErrorCode::Io, path_ + ": cannot write MAVLink frame (" +
                                     std::strerror(n < 0 ? errno : EIO) + ")");
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace uav
