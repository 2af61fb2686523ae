// FrameSource implementations: image directories and OpenCV videoio captures (file, camera).
#include "frame_source.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "uav/error.hpp"
#include "uav/image_io.hpp"

namespace uav::cli {

namespace fs = std::filesystem;

namespace {

class DirectorySource : public FrameSource {
 public:
  DirectorySource(std::vector<fs::path> lefts, std::vector<fs::path> rights, int input_bits)
      : lefts_(std::move(lefts)), rights_(std::move(rights)), input_bits_(input_bits) {
    check_input_bits(input_bits_);
    if (!rights_.empty() && rights_.size() != lefts_.size())
      throw Error(ErrorCode::InvalidArgument, "stereo frames: " + std::to_string(lefts_.size()) +
                                                  " left images but " +
                                                  std::to_string(rights_.size()) + " right images");
  }
  bool next(SourceFrame& f) override {
    if (next_ >= lefts_.size()) return false;
    f.index = next_;
    if (rights_.empty()) {
      f.left = read_image_gray(lefts_[next_].string(), input_bits_, &f.bits);
      f.right = cv::Mat();
    } else {
      f.bits = read_pair_gray(lefts_[next_].string(), rights_[next_].string(), input_bits_, f.left,
                              f.right);
    }
    f.time_s = name_seconds(lefts_[next_]);
    f.name = lefts_[next_].filename().string();
    ++next_;
    return true;
  }
  std::size_t size() const override { return lefts_.size(); }

 private:
  std::vector<fs::path> lefts_, rights_;
  int input_bits_;
  std::size_t next_ = 0;
};

/// Grey copy of a captured frame, split into halves for side-by-side stereo.
void split_frame(const cv::Mat& frame, bool stereo, int input_bits, const std::string& what,
                 SourceFrame& f) {
  f.bits = input_bit_depth(input_bits, frame);
  cv::Mat grey = to_gray8(frame, f.bits, what);
  if (grey.data == frame.data) grey = grey.clone();
  if (!stereo) {
    f.left = grey;
    f.right = cv::Mat();
    return;
  }
  if (grey.cols % 2 != 0)
    throw Error(ErrorCode::InvalidArgument, what + ": side-by-side stereo frames need an even " +
                                                "width, got " + std::to_string(grey.cols));
  const int w = grey.cols / 2;
  f.left = grey(cv::Rect(0, 0, w, grey.rows)).clone();
  f.right = grey(cv::Rect(w, 0, w, grey.rows)).clone();
}

class CaptureSource : public FrameSource {
 public:
  CaptureSource(std::unique_ptr<cv::VideoCapture> cap, bool stereo, bool live, int input_bits,
                std::string what)
      : cap_(std::move(cap)),
        stereo_(stereo),
        live_(live),
        input_bits_(input_bits),
        what_(std::move(what)) {
    check_input_bits(input_bits_);
    fps_ = cap_->get(cv::CAP_PROP_FPS);
    const double n = live_ ? 0.0 : cap_->get(cv::CAP_PROP_FRAME_COUNT);
    size_ = n > 0 && std::isfinite(n) ? std::size_t(n) : 0;
  }
  bool next(SourceFrame& f) override {
    cv::Mat frame;
    if (!cap_->read(frame) || frame.empty()) return false;
    f.index = next_;
    f.name = "frame " + std::to_string(next_);
    split_frame(frame, stereo_, input_bits_, what_, f);
    f.live = live_;
    if (live_) {
      const auto now = std::chrono::steady_clock::now();
      if (next_ == 0) start_ = now;
      f.time_s = std::chrono::duration<double>(now - start_).count();
    } else {
      f.time_s = video_time();
    }
    ++next_;
    return true;
  }
  std::size_t size() const override { return size_; }

 private:
  /// The container's position of the frame just read, kept only while it increases; else the
  /// frame index over the nominal rate.
  double video_time() {
    const double ms = cap_->get(cv::CAP_PROP_POS_MSEC);
    const double by_index = fps_ > 0 ? double(next_) / fps_ : double(next_);
    if (!(std::isfinite(ms) && ms >= 0 && (next_ == 0 || ms * 1e-3 > last_s_)))
      position_ok_ = false;
    last_s_ = ms * 1e-3;
    return position_ok_ ? last_s_ : by_index;
  }
  std::unique_ptr<cv::VideoCapture> cap_;
  bool stereo_, live_;
  int input_bits_;
  std::string what_;
  double fps_ = 0, last_s_ = 0;
  bool position_ok_ = true;
  std::size_t size_ = 0, next_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::optional<double> name_seconds(const fs::path& file) {
  const std::string s = file.stem().string();
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long long ns = std::stoll(s);
  return double(ns / 1000000000LL) + double(ns % 1000000000LL) * 1e-9;
}

std::unique_ptr<FrameSource> directory_source(std::vector<fs::path> lefts,
                                              std::vector<fs::path> rights, int input_bits) {
  return std::make_unique<DirectorySource>(std::move(lefts), std::move(rights), input_bits);
}

std::unique_ptr<FrameSource> video_source(const std::string& file, bool stereo, int input_bits) {
  if (file.find('!') != std::string::npos) {  // a GStreamer pipeline: a live source
    auto cap = std::make_unique<cv::VideoCapture>(file, cv::CAP_GSTREAMER);
    if (!cap->isOpened())
      throw Error(ErrorCode::Io, "--video '" + file +
                                     "': cannot open the GStreamer pipeline (OpenCV without "
                                     "GStreamer, or the pipeline does not start)");
    return std::make_unique<CaptureSource>(std::move(cap), stereo, true, input_bits,
                                           "--video pipeline");
  }
  if (file.find('%') != std::string::npos) {  // a numbered image sequence
    auto cap = std::make_unique<cv::VideoCapture>(file, cv::CAP_IMAGES);
    if (!cap->isOpened())
      throw Error(ErrorCode::Io, "--video " + file + ": no image file matches the pattern");
    return std::make_unique<CaptureSource>(std::move(cap), stereo, false, input_bits,
                                           "--video " + file);
  }
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw Error(ErrorCode::Io, "--video " + file + ": no such file");
  auto cap = std::make_unique<cv::VideoCapture>(file);
  if (!cap->isOpened())
    throw Error(ErrorCode::Io,
                "--video " + file + ": cannot open (not a video, or no decoder for its codec)");
  return std::make_unique<CaptureSource>(std::move(cap), stereo, false, input_bits,
                                         "--video " + file);
}

std::unique_ptr<FrameSource> camera_source(int index, bool stereo, int input_bits) {
  if (index < 0)
    throw Error(ErrorCode::InvalidArgument,
                "--camera-index " + std::to_string(index) + ": must be >= 0");
  auto cap = std::make_unique<cv::VideoCapture>(index);
  if (!cap->isOpened())
    throw Error(ErrorCode::Io, "--camera-index " + std::to_string(index) + ": cannot open camera " +
                                   std::to_string(index) + " (no such device, or it is busy)");
  return std::make_unique<CaptureSource>(std::move(cap), stereo, true, input_bits,
                                         "--camera-index " + std::to_string(index));
}

}  // namespace uav::cli
