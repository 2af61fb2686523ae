// Replays every kept fuzz input (tests/fuzz_regressions/<target>/, crashing inputs the fuzzers
// once found, and the seeds in fuzz/seeds/<target>/) through the fuzz harnesses: none may
// crash or let anything but a caught uav::Error escape (under ASan/UBSan: no report either).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/harnesses.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;

using Harness = void (*)(const uint8_t*, size_t);

// Every regular file under the target's regression and seed folders.
std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  for (const std::string dir : {"/tests/fuzz_regressions/", "/fuzz/seeds/"}) {
    const fs::path d = std::string(UAV_SOURCE_DIR) + dir + target;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  return files;
}

// Runs each input; returns how many there were.
size_t replay(const std::string& target, Harness harness) {
  const auto files = inputs_of(target);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(harness(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  }
  return files.size();
}

TEST(FuzzRegressions, Calibration) {
  EXPECT_GT(replay("fuzz_calibration", fuzz::fuzz_calibration), 0u);
}
TEST(FuzzRegressions, Poses) {
  EXPECT_GT(replay("fuzz_poses", fuzz::fuzz_poses), 0u);
}
TEST(FuzzRegressions, Pfm) {
  EXPECT_GT(replay("fuzz_pfm", fuzz::fuzz_pfm), 0u);
}
TEST(FuzzRegressions, Stereo) {
  replay("fuzz_stereo", fuzz::fuzz_stereo);
}
TEST(FuzzRegressions, Mavlink) {
  EXPECT_GT(replay("fuzz_mavlink", fuzz::fuzz_mavlink), 0u);
}
TEST(FuzzRegressions, Mono) {
  EXPECT_GT(replay("fuzz_mono", fuzz::fuzz_mono), 0u);
}

}  // namespace
}  // namespace uav
