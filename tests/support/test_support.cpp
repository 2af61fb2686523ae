// Shared test and benchmark helpers (see test_support.hpp).
#include "support/test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "uav/error.hpp"

namespace uav::testkit {

Runtime* opencl_runtime(std::string* why) {
  static std::once_flag once;
  static std::unique_ptr<Runtime> rt;
  static std::string problem;
  std::call_once(once, [] {
    RuntimeOptions o;
    o.backend = Backend::OpenCL;
    o.strict = true;
    try {
      rt = std::make_unique<Runtime>(o);
    } catch (const Error& e) {
      problem = e.what();
    }
  });
  if (why) *why = problem;
  return rt.get();
}

Runtime& fallback_runtime() {
  static Runtime rt([] {
    RuntimeOptions o;
    o.backend = Backend::Fallback;
    o.strict = true;
    return o;
  }());
  return rt;
}

std::string GridSize::name() const {
  return std::to_string(width) + "x" + std::to_string(height) + (padded ? "_padded" : "");
}

const std::vector<GridSize>& parity_sizes() {
  static const std::vector<GridSize> sizes{
      {1, 1, false}, {7, 5, false}, {631, 479, false}, {64, 48, true}, {1280, 720, false}};
  return sizes;
}

cv::Mat random_image(const GridSize& s, int type, unsigned seed, double lo, double hi) {
  cv::RNG rng(seed);
  cv::Mat full(s.height + (s.padded ? 6 : 0), s.width + (s.padded ? 13 : 0), type);
  if (CV_MAT_DEPTH(type) == CV_8U)
    rng.fill(full, cv::RNG::UNIFORM, 0, 256);
  else
    rng.fill(full, cv::RNG::UNIFORM, lo, hi);
  if (!s.padded) return full;
  return full(cv::Rect(5, 3, s.width, s.height));
}

cv::Mat scene_image(cv::Size size, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat m(size, CV_8UC1, cv::Scalar(90));
  cv::Mat noise(size, CV_8UC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 60);
  m += noise;
  for (int i = 0; i < 40; ++i) {
    cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    int r = rng.uniform(3, std::max(4, size.width / 10));
    cv::circle(m, c, r, cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
    cv::rectangle(m,
                  cv::Rect(rng.uniform(0, size.width), rng.uniform(0, size.height), r, r / 2 + 1),
                  cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
  }
  cv::GaussianBlur(m, m, cv::Size(3, 3), 0.8);
  return m;
}

std::string exact_mismatch(const cv::Mat& a, const cv::Mat& b, int max_report) {
  if (a.size() != b.size() || a.type() != b.type())
    return "size/type differ: " + std::to_string(a.cols) + "x" + std::to_string(a.rows) + " " +
           cv::typeToString(a.type()) + " vs " + std::to_string(b.cols) + "x" +
           std::to_string(b.rows) + " " + cv::typeToString(b.type());
  cv::Mat diff;
  cv::compare(a.reshape(1), b.reshape(1), diff, cv::CMP_NE);
  const int n = cv::countNonZero(diff);
  if (n == 0) return "";
  std::ostringstream s;
  s << n << " of " << a.total() * a.channels() << " values differ; first:";
  std::vector<cv::Point> where;
  cv::findNonZero(diff, where);
  cv::Mat a1 = a.reshape(1), b1 = b.reshape(1);
  a1.convertTo(a1, CV_64F);
  b1.convertTo(b1, CV_64F);
  for (int i = 0; i < std::min<int>(max_report, where.size()); ++i)
    s << " (" << where[i].x << "," << where[i].y << "): " << a1.at<double>(where[i]) << " vs "
      << b1.at<double>(where[i]) << ";";
  return s.str();
}

std::string float_mismatch(const cv::Mat& a, const cv::Mat& b, double rel, double abs) {
  if (a.size() != b.size() || a.type() != b.type()) return exact_mismatch(a, b);
  cv::Mat a1, b1;
  a.reshape(1).convertTo(a1, CV_64F);
  b.reshape(1).convertTo(b1, CV_64F);
  int bad = 0;
  std::ostringstream s;
  for (int y = 0; y < a1.rows; ++y)
    for (int x = 0; x < a1.cols; ++x) {
      const double va = a1.at<double>(y, x), vb = b1.at<double>(y, x);
      if (std::abs(va - vb) <= std::max(rel * std::abs(vb), abs)) continue;
      if (bad++ < 5) s << " (" << x << "," << y << "): " << va << " vs " << vb << ";";
    }
  if (bad == 0) return "";
  return std::to_string(bad) + " values outside tolerance; first:" + s.str();
}

double max_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat a1, b1;
  a.convertTo(a1, CV_64F);
  b.convertTo(b1, CV_64F);
  return cv::norm(a1, b1, cv::NORM_INF);
}

std::string data_dir() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("UAV_DATA_DIR");
  std::string dir = env && *env ? env : std::string(UAV_SOURCE_DIR) + "/../shared/data";
  return fs::is_directory(dir) ? dir : "";
}

std::string data_path(const std::string& rel, std::string* why) {
  const std::string root = data_dir();
  if (root.empty()) {
    if (why) *why = "no data directory (set UAV_DATA_DIR or provide ../shared/data)";
    return "";
  }
  const std::string path = root + "/" + rel;
  if (std::filesystem::exists(path)) return path;
  if (why) *why = path + " not found";
  return "";
}

}  // namespace uav::testkit

namespace uav::testkit {
bool opencl_required() {
  const char* v = std::getenv("UAV_REQUIRE_OPENCL");
  return v && std::string(v) == "1";
}
bool data_required() {
  const char* v = std::getenv("UAV_REQUIRE_DATA");
  return v && std::string(v) == "1";
}
}  // namespace uav::testkit
