// Writes MAVLink frames with uavision (OUT_DIR/frames.bin) and the values every frame must
// decode to (OUT_DIR/expected.json), for check.mjs to read back with node-mavlink.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/ray_cast_depth.hpp"
#include "uav/mavlink_sink.hpp"
#include "uav/obstacle_distance.hpp"

namespace {

using nlohmann::json;
using uav::ObstacleDistance;
using uav::testkit::Pinhole;
using uav::testkit::SyntheticScene;

json fields_of(const ObstacleDistance& od) {
  return {{"time_usec", std::to_string(od.time_usec)},
          {"sensor_type", od.sensor_type},
          {"distances", od.distances_cm},
          {"increment", std::clamp(std::lround(od.increment_deg), 1L, 255L)},
          {"min_distance", od.min_distance_cm},
          {"max_distance", od.max_distance_cm},
          {"increment_f", static_cast<double>(od.increment_deg)},
          {"angle_offset", static_cast<double>(od.angle_offset_deg)},
          {"frame", od.frame}};
}

json heartbeat_fields() {
  const uav::mavlink::Heartbeat hb;
  return {{"type", hb.type},
          {"autopilot", hb.autopilot},
          {"base_mode", hb.base_mode},
          {"custom_mode", hb.custom_mode},
          {"system_status", hb.system_status},
          {"mavlink_version", hb.mavlink_version}};
}

/// Publishes through `link` to the file and records what each frame must decode to.
void publish(uav::MavlinkLink& link, uav::MavlinkSink& sink, const ObstacleDistance& od,
             double now_s, json& expected) {
  for (const uav::MavlinkFrame& f : link.encode(od, now_s)) {
    sink.write(f);
    const std::uint32_t msgid = f[7] | f[8] << 8 | f[9] << 16;
    expected.push_back({{"msgid", msgid},
                        {"seq", f[4]},
                        {"sysid", link.sysid()},
                        {"compid", link.compid()},
                        {"payload_length", f[1]},
                        {"fields", msgid == 0 ? heartbeat_fields() : fields_of(od)}});
  }
}

/// Fans from the obstacle-distance code on ray-cast scenes, plus edge cases.
std::vector<ObstacleDistance> fans() {
  const Pinhole cam;
  const auto depth = [&](const SyntheticScene& s, const uav::ObstacleDistanceParams& p) {
    return uav::obstacle_distance_from_depth(s.render(cam), cam.fx, cam.fy, cam.cx, cam.cy, p);
  };
  uav::ObstacleDistanceParams ground;
  ground.ground = uav::GroundPlane{{0, -1, 0}, 0.5, 0};
  Pinhole narrow = cam;
  narrow.fx = narrow.fy = 1000;
  std::vector<ObstacleDistance> out = {
      depth(SyntheticScene().plane({0, 0, 1}, -3), {}),
      depth(SyntheticScene().plane({0, 0, 1}, -8).pole(1.0, 2.0, 0.1), {}),
      depth(SyntheticScene().plane({0, 1, 0}, -0.5).plane({0, 0, 1}, -6), ground),
      depth(SyntheticScene(), {}),
      uav::obstacle_distance_from_depth(SyntheticScene().plane({0, 0, 1}, -3).render(narrow),
                                        narrow.fx, narrow.fy, narrow.cx, narrow.cy, {}),
      uav::obstacle_distance_from_points({{-1, 0, 2}, {0.5f, 0.2f, 0.3f}}, 90,
                                         [] {
                                           uav::ObstacleDistanceParams p;
                                           p.min_points = 1;
                                           return p;
                                         }()),
  };
  ObstacleDistance truncated = out[0];  // frame 0 and angle_offset 0: trailing zeros cut
  truncated.frame = 0;
  truncated.angle_offset_deg = 0;
  out.push_back(truncated);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i].time_usec = (i % 2 ? (std::uint64_t(1) << 60) : 1700000000000000ull) + 1000 * i;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    std::filesystem::remove(dir / "frames.bin");
    uav::MavlinkFileSink sink((dir / "frames.bin").string());
    json expected = json::array();
    const std::vector<ObstacleDistance> all = fans();
    uav::MavlinkLink a(1, 196);  // default ids; sequence starts near the wrap
    a.set_next_seq(250);
    uav::MavlinkLink b(42, 197);
    for (int k = 0; k < 14; ++k) {
      publish(a, sink, all[k % all.size()], 0.1 * k, expected);  // heartbeats at 0 s and 1 s
      if (k % 5 == 0) publish(b, sink, all[(k + 3) % all.size()], 0.25 * k, expected);
    }
    std::ofstream(dir / "expected.json") << expected.dump(1) << "\n";
    std::printf("wrote %zu frames to %s\n", expected.size(), (dir / "frames.bin").c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_frames: %s\n", e.what());
    return 1;
  }
  return 0;
}
