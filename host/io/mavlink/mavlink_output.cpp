// MavlinkOutput: one link's frames fanned out to every sink, failures counted, not thrown.
#include "uav/error.hpp"
#include "uav/mavlink_sink.hpp"

namespace uav {

void MavlinkOutput::send(const MavlinkFrame& frame) {
  for (const auto& sink : sinks_) {
    try {
      sink->write(frame);
      ++sent_;
    } catch (const Error& e) {
      ++send_errors_;
      last_error_ = e.what();
    }
  }
}

void MavlinkOutput::publish(const ObstacleDistance& od, double now_s) {
  for (const MavlinkFrame& f : link_.encode(od, now_s)) send(f);
}

}  // namespace uav
