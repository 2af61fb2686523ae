// libFuzzer entry point; the build picks the harness with -DUAV_FUZZ_HARNESS=<name>.
#include "harnesses.hpp"

#ifndef UAV_FUZZ_HARNESS
#error "UAV_FUZZ_HARNESS (the harness function's name) must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uav::fuzz::UAV_FUZZ_HARNESS(data, size);
  return 0;
}
