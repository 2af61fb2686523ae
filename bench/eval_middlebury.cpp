// uav_eval_middlebury: bad-pixel rates, density and time of sad_disparity against cv::StereoBM
// on the Middlebury 2001/2003 pairs, printed as a markdown table.
// Usage: uav_eval_middlebury [runs]   (data from UAV_DATA_DIR or ../shared/data)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "median_time.hpp"
#include "support/middlebury.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/stereo_eval.hpp"

int main(int argc, char** argv) {
  using namespace uav;
  using bench::median_ms;
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const std::string data = testkit::data_dir();
  if (data.empty()) {
    std::fprintf(stderr, "no data directory (set UAV_DATA_DIR)\n");
    return 1;
  }
  Runtime* cl = testkit::opencl_runtime();
  std::printf(
      "| pair | size | D | ours bad-1 | ours bad-2 | ours density | StereoBM bad-1 | "
      "StereoBM bad-2 | StereoBM density | ours fallback ms | ours OpenCL ms | StereoBM ms |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : testkit::middlebury_cases()) {
    testkit::MiddleburyPair pair;
    if (!testkit::load_middlebury(data, c, pair)) {
      std::fprintf(stderr, "%s: missing under %s/middlebury\n", c.name, data.c_str());
      return 1;
    }
    const SadParams p = testkit::middlebury_params(c);
    auto bm = testkit::middlebury_stereobm(c);
    cv::Mat ours, ours_cl, ref;
    std::vector<std::function<void()>> fns{
        [&] { sad_disparity(testkit::fallback_runtime(), pair.left, pair.right, ours, p); },
        [&] { bm->compute(pair.left, pair.right, ref); }};
    if (cl) fns.push_back([&] { sad_disparity(*cl, pair.left, pair.right, ours_cl, p); });
    const std::vector<double> t = median_ms(runs, fns);
    if (cl && cv::norm(ours, ours_cl, cv::NORM_INF) != 0) {
      std::fprintf(stderr, "%s: OpenCL and fallback disparities differ\n", c.name);
      return 1;
    }
    const DisparityScore a =
        score_disparity(testkit::disparity_px(ours), pair.gt_px, c.num_disparities);
    const DisparityScore b =
        score_disparity(testkit::disparity_px(ref), pair.gt_px, c.num_disparities);
    std::printf(
        "| %s | %dx%d | %d | %.2f%% | %.2f%% | %.1f%% | %.2f%% | %.2f%% | %.1f%% | %.2f | %s | "
        "%.2f |\n",
        c.name, pair.left.cols, pair.left.rows, c.num_disparities, 100 * a.bad1, 100 * a.bad2,
        100 * a.density, 100 * b.bad1, 100 * b.bad2, 100 * b.density, t[0],
        cl ? cv::format("%.2f", t[2]).c_str() : "n/a", t[1]);
  }
  std::printf(
      "\nblock %d, XSOBEL cap 31, bad-k: |d - gt| > k px over valid pixels with ground "
      "truth and x >= D; density: valid / pixels with ground truth and x >= D.\n",
      testkit::kMiddleburyBlock);
  return 0;
}
