// Parsing of MAVLink link specs and the internal makers of the udpin and serial links.
#pragma once
#include <memory>
#include <string>

#include "uav/mavlink_sink.hpp"

namespace uav::detail {

/// "SCHEME:HEAD:TAIL" split at the last colon; HEAD loses "[v6]" brackets. Throws
/// Error{InvalidArgument} quoting `spec` and `form` when a part is missing.
struct SpecParts {
  std::string head, tail;
};
SpecParts split_spec(const std::string& spec, const std::string& scheme, const char* form);

/// TAIL as an integer in [lo, hi]; throws Error{InvalidArgument} quoting spec and form.
int spec_number(const std::string& spec, const std::string& tail, const char* what, int lo, int hi,
                const char* form);

/// The termios speed constant of `baud`; 0 when unsupported.
unsigned serial_speed(int baud);

std::unique_ptr<MavlinkTransport> open_udpin(const std::string& spec);
std::unique_ptr<MavlinkTransport> open_serial(const std::string& spec);

constexpr const char* kUdpForm = "udp:HOST:PORT, e.g. udp:127.0.0.1:14580";
constexpr const char* kUdpinForm = "udpin:IP:PORT, e.g. udpin:0.0.0.0:14540";
constexpr const char* kSerialForm = "serial:DEVICE:BAUD, e.g. serial:/dev/ttyUSB0:921600";

}  // namespace uav::detail
