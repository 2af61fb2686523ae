// Frame sources of `uavision sequence`: image directories, a video file or a camera (OpenCV
// videoio), stereo (two directories, or side-by-side frames split in halves) or mono.
#pragma once
#include <cstddef>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace uav::cli {

/// One frame as read from a source.
struct SourceFrame {
  std::size_t index = 0;         ///< position in the source, from 0
  cv::Mat left;                  ///< CV_8UC1; the only image of a mono source
  cv::Mat right;                 ///< CV_8UC1; empty for a mono source
  std::optional<double> time_s;  ///< the source's time of the frame, seconds (see the makers)
  std::string name;              ///< the file name, or "frame N" for video and camera frames
  /// The bit depth the frame was read with (image_io.hpp input_bit_depth): 8 for 8-bit frames.
  int bits = 8;
  /// A live source (a camera, a GStreamer pipeline): time_s counts from its first frame and
  /// the wall clock is the capture time an autopilot can use.
  bool live = false;
};

/// A sequence of frames read one at a time. Single-threaded object.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame into `f`; false at the end. Throws Error{Io} for unreadable frames.
  virtual bool next(SourceFrame& f) = 0;
  /// Frames in the source when known up front; 0 when unknown (a camera, some videos).
  virtual std::size_t size() const = 0;
};

/// Every source turns its frames into 8-bit grey by the one bit-depth rule (image_io.hpp
/// input_bit_depth) with `input_bits` (0 = automatic: a PNG's sBIT chunk, else the highest set
/// bit of the frame or pair), so 12-bit samples in 16-bit frames keep their contrast.

/// Frames from files in name order: stereo pairs lefts[i], rights[i], or mono frames (`rights`
/// empty). time_s is the file name read as nanoseconds (the ASL layout) when it is one, else
/// unset. Throws Error{InvalidArgument} when both lists are given with different lengths.
std::unique_ptr<FrameSource> directory_source(std::vector<std::filesystem::path> lefts,
                                              std::vector<std::filesystem::path> rights,
                                              int input_bits);

/// Frames of a video file. `stereo`: each frame holds the left image in its left half and the
/// right image in its right half (even width); otherwise the whole frame is the image. time_s
/// is the frame's position in the video (seconds from its start; index / fps when the
/// container gives no position). Colour frames are converted to grey. Throws Error{Io} naming
/// `--video` and the file when it is missing or cannot be opened (no decoder for it). A `file`
/// holding '!' is a GStreamer pipeline (ending in appsink), opened as a live source whose
/// time_s is the steady clock since its first frame, like a camera's. A `file` holding '%' is
/// a numbered image sequence (OpenCV's printf pattern, e.g. frames/%04d.png, 16-bit frames
/// kept), read at a nominal 1 frame per second.
std::unique_ptr<FrameSource> video_source(const std::string& file, bool stereo, int input_bits);

/// Frames of camera `index` (OpenCV videoio), split as video_source. time_s is the steady
/// clock time since the first frame. Throws Error{Io} naming `--camera-index` when the camera
/// cannot be opened.
std::unique_ptr<FrameSource> camera_source(int index, bool stereo, int input_bits);

/// Seconds of an ASL frame name (nanoseconds, up to 19 digits); nullopt for other names.
std::optional<double> name_seconds(const std::filesystem::path& file);

}  // namespace uav::cli
