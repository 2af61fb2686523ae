// uavision box-filter: runs the box_filter op on an image (or a generated pattern) and writes
// the input, the output and result.json with the backend and the median time.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "arg_parsing.hpp"
#include "commands.hpp"
#include "uav/box_filter.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"

namespace uav::cli {

namespace {

struct BoxArgs {
  std::string in, out, size = "640x480";
  int ksize = 9, repeat = 20;
  BackendFlags flags;
};

// Checkerboard, rings and seeded noise: edges of every orientation for a filter to smooth.
cv::Mat test_pattern(cv::Size size) {
  cv::Mat m(size, CV_8UC1);
  cv::RNG rng(42);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const bool check = ((x / 32) + (y / 32)) % 2 == 0;
      const double r = std::hypot(x - size.width / 2.0, y - size.height / 2.0);
      const int ring = int(r / 12) % 2 ? 60 : 0;
      m.at<uchar>(y, x) = cv::saturate_cast<uchar>((check ? 170 : 50) + ring + rng.gaussian(12));
    }
  return m;
}

int run(const BoxArgs& a) {
  ensure_output_dir(a.out);
  cv::Mat src = a.in.empty() ? test_pattern(parse_size("--size", a.size)) : read_image_gray(a.in);
  auto rt = a.flags.make_runtime();
  BoxFilterParams p;
  p.ksize = a.ksize;
  cv::Mat dst;
  box_filter(*rt, src, dst, p);  // warm-up (builds the OpenCL program once)
  std::vector<double> ms;
  for (int i = 0; i < a.repeat; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    box_filter(*rt, src, dst, p);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  write_image(a.out + "/input.png", src);
  write_image(a.out + "/box_filter.png", dst);
  nlohmann::json j{{"backend", rt->describe()},
                   {"image_size", {src.cols, src.rows}},
                   {"ksize", a.ksize},
                   {"timing_ms", {{"median", ms[ms.size() / 2]}, {"runs", a.repeat}}},
                   {"program_build_ms", rt->stats().program_build_ms}};
  write_file(a.out + "/result.json", j.dump(2) + "\n");
  std::cout << "box_filter " << a.ksize << "x" << a.ksize << " on " << src.cols << "x" << src.rows
            << " with " << rt->describe() << ": median " << ms[ms.size() / 2] << " ms\n"
            << "wrote " << a.out << "/{input.png,box_filter.png,result.json}\n";
  return 0;
}

}  // namespace

void add_box_filter(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("box-filter", "Mean-filter an image (or a generated pattern)");
  auto a = std::make_shared<BoxArgs>();
  cmd->add_option("--in", a->in, "input image (default: a generated pattern)");
  cmd->add_option("--size", a->size, "generated pattern size WxH");
  cmd->add_option("--ksize", a->ksize, "odd window size 1..31")->check(odd_in_range(1, 31));
  cmd->add_option("--repeat", a->repeat, "timed runs")->check(CLI::Range(1, 10000));
  cmd->add_option("--out", a->out, "output directory")->required();
  a->flags.add_to(cmd);
  cmd->callback([&action, a] {
    if (a->in.empty()) parse_size("--size", a->size);  // checked at parse time: exit code 2
    action = [a] { return run(*a); };
  });
}

}  // namespace uav::cli
