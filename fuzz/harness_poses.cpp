// Fuzz harness: the TUM trajectory and EuRoC ground-truth readers on arbitrary text.
#include <uav/error.hpp>
#include <uav/poses.hpp>

#include "fuzz_input_file.hpp"
#include "harnesses.hpp"

namespace uav::fuzz {

void fuzz_poses(const uint8_t* data, size_t size) {
  uav::fuzz::InputFile file(data, size, ".txt");
  std::vector<std::string> warnings;
  try {
    uav::read_tum_trajectory(file.path(), &warnings);
  } catch (const uav::Error&) {
  }
  try {
    uav::read_euroc_groundtruth(file.path(), &warnings);
  } catch (const uav::Error&) {
  }
}

}  // namespace uav::fuzz
