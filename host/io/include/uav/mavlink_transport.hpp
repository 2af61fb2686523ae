// Opening a two-way MAVLink link (MavlinkTransport, mavlink_sink.hpp) from its spec.
#pragma once
#include <memory>
#include <string>

#include "uav/mavlink_sink.hpp"

namespace uav {

/// Opens a link:
///  * "udp:HOST:PORT": MavlinkUdpSink - sends to HOST:PORT from one socket and reads what
///    comes back to it (the autopilot, or a MAVProxy / mavlink-router udpin port, answers);
///  * "udpin:IP:PORT": listens on IP:PORT (0.0.0.0: every interface) and sends to whoever
///    sent the last datagram (write() throws Error{Io} "no peer yet" until someone has);
///  * "serial:DEVICE:BAUD": raw 8N1 termios, no flow control, for an autopilot's TELEM port;
///    BAUD one of 9600 19200 38400 57600 115200 230400 460800 500000 921600 1000000 1500000
///    2000000 3000000.
/// Throws Error{InvalidArgument} quoting the spec for a malformed one, Error{Io} naming it
/// when it cannot be opened (no such device, not a serial device, address in use).
std::unique_ptr<MavlinkTransport> open_mavlink_transport(const std::string& spec);

/// Checks the form of a spec (scheme, host or device, port or baud) without opening
/// anything; throws Error{InvalidArgument} as open_mavlink_transport.
void check_mavlink_transport_spec(const std::string& spec);

}  // namespace uav
