// Fuzz harness: the PFM reader on arbitrary bytes.
#include <uav/error.hpp>
#include <uav/formats.hpp>

#include "fuzz_input_file.hpp"
#include "harnesses.hpp"

namespace uav::fuzz {

void fuzz_pfm(const uint8_t* data, size_t size) {
  uav::fuzz::InputFile file(data, size, ".pfm");
  try {
    uav::read_pfm(file.path());
  } catch (const uav::Error&) {
  }
}

}  // namespace uav::fuzz
