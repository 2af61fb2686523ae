// open_mavlink_transport: the link kind from the spec's scheme.
#include "uav/mavlink_transport.hpp"

#include "mavlink/transport_specs.hpp"
#include "uav/error.hpp"

namespace uav {

namespace {

bool has_scheme(const std::string& spec, const char* scheme) {
  const std::string prefix = std::string(scheme) + ":";
  return spec.compare(0, prefix.size(), prefix) == 0;
}

[[noreturn]] void unknown_scheme(const std::string& spec) {
  throw Error(ErrorCode::InvalidArgument, "mavlink endpoint '" + spec + "': expected " +
                                              detail::kUdpForm + ", " + detail::kUdpinForm +
                                              ", or " + detail::kSerialForm);
}

}  // namespace

void check_mavlink_transport_spec(const std::string& spec) {
  if (has_scheme(spec, "udp")) {
    MavlinkUdpSink::parse_spec(spec);
  } else if (has_scheme(spec, "udpin")) {
    const detail::SpecParts p = detail::split_spec(spec, "udpin", detail::kUdpinForm);
    detail::spec_number(spec, p.tail, "port", 1, 65535, detail::kUdpinForm);
  } else if (has_scheme(spec, "serial")) {
    const detail::SpecParts p = detail::split_spec(spec, "serial", detail::kSerialForm);
    const int baud =
        detail::spec_number(spec, p.tail, "baud rate", 1, 4000000, detail::kSerialForm);
    if (detail::serial_speed(baud) == 0)
      throw Error(ErrorCode::InvalidArgument, "mavlink endpoint '" + spec + "': baud rate " +
                                                  p.tail + " is not supported (expected " +
                                                  detail::kSerialForm + ")");
  } else {
    unknown_scheme(spec);
  }
}

std::unique_ptr<MavlinkTransport> open_mavlink_transport(const std::string& spec) {
  check_mavlink_transport_spec(spec);
  if (has_scheme(spec, "udp")) return std::make_unique<MavlinkUdpSink>(spec);
  if (has_scheme(spec, "udpin")) return detail::open_udpin(spec);
  return detail::open_serial(spec);
}

}  // namespace uav
