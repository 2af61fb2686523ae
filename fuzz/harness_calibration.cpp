// Fuzz harness: the calibration readers on arbitrary file contents (YAML and plain forms).
#include <uav/calibration.hpp>
#include <uav/error.hpp>

#include "fuzz_input_file.hpp"
#include "harnesses.hpp"

namespace uav::fuzz {

void fuzz_calibration(const uint8_t* data, size_t size) {
  uav::fuzz::InputFile file(data, size, ".yaml");
  try {
    uav::read_stereo_calibration(file.path());
  } catch (const uav::Error&) {
  }
  try {
    uav::read_camera_intrinsics(file.path());
  } catch (const uav::Error&) {
  }
}

}  // namespace uav::fuzz
