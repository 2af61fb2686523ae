// UAV_TRACE through the CLI: the stereo pipeline's timeline (README.md, environment variables).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using testkit::run_cli;

struct Span {
  int thread;
  std::string name;
  long long wall0, wall1, cpu0, cpu1;
};

std::vector<Span> read_trace(const std::string& path) {
  std::vector<Span> spans;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Span sp;
    if (s >> sp.thread >> sp.name >> sp.wall0 >> sp.wall1 >> sp.cpu0 >> sp.cpu1)
      spans.push_back(sp);
  }
  return spans;
}

TEST(CliTrace, StereoWritesEachFramesStagesPerThreadNested) {
  const std::string dir = testkit::scratch_dir("cli_trace_" + std::to_string(getpid()));
  auto r = run_cli("synth --seed 105 --size 320x240 --focal 225 --out " + dir + "/scene");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* side : {"left", "right"}) {
    fs::create_directories(dir + "/" + side);
    for (int i = 0; i < 3; ++i)
      fs::copy_file(dir + "/scene/" + side + ".png",
                    dir + "/" + side + "/" + std::to_string(i) + ".png");
  }
  const std::string cmd = "stereo --calib " + dir + "/scene/calib.yaml --left-dir " + dir +
                          "/left --right-dir " + dir + "/right --backend fallback --out ";
  r = run_cli(cmd + dir + "/o1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/trace.txt"));
  r = run_cli(cmd + dir + "/o2", "UAV_TRACE=" + dir + "/trace.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Span> spans = read_trace(dir + "/trace.txt");
  ASSERT_FALSE(spans.empty());
  std::map<std::string, int> count;
  for (const Span& s : spans) {
    ++count[s.name];
    EXPECT_LE(s.wall0, s.wall1) << s.name;
    EXPECT_LE(s.cpu0, s.cpu1) << s.name;
  }
  EXPECT_EQ(count["frame"], 3);
  for (const char* stage :
       {"sgm", "sgm.census", "sgm.costs", "sgm.aggregate", "sgm.select", "sgm.median", "fill.plan",
        "fill.apply", "depth", "ground.fit", "noise.mixed", "surfaces", "reconstruct",
        "planes.refit", "band_masks", "obstacles", "feasible", "pool.band"})
    EXPECT_GT(count[stage], 0) << stage;
  EXPECT_EQ(count["sgm.select"], 3 * 240);  // one per row and frame
  // On each thread, two spans are disjoint or one holds the other; every stage lies within a
  // frame.
  std::map<int, std::vector<Span>> by_thread;
  for (const Span& s : spans) by_thread[s.thread].push_back(s);
  for (auto& [t, v] : by_thread) {
    std::sort(v.begin(), v.end(), [](const Span& a, const Span& b) {
      return a.wall0 != b.wall0 ? a.wall0 < b.wall0 : a.wall1 > b.wall1;
    });
    std::vector<const Span*> open;
    for (const Span& s : v) {
      while (!open.empty() && open.back()->wall1 <= s.wall0) open.pop_back();
      if (!open.empty()) {
        EXPECT_LE(s.wall1, open.back()->wall1) << s.name << " in " << open.back()->name;
      }
      open.push_back(&s);
    }
  }
  std::vector<std::pair<long long, long long>> frames;
  for (const Span& s : spans)
    if (s.name == "frame") frames.emplace_back(s.wall0, s.wall1);
  for (const Span& s : spans) {
    if (s.name == "frame" || s.name == "pool.band" || s.name == "pool.wait") continue;
    EXPECT_TRUE(std::any_of(frames.begin(), frames.end(), [&](const auto& f) {
      return f.first <= s.wall0 && s.wall1 <= f.second;
    })) << s.name;
  }
}

}  // namespace
}  // namespace uav
