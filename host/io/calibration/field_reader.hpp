// FieldReader: strict typed access to the fields of an OpenCV FileStorage file (YAML/XML/JSON)
// with errors naming the file and the field. Internal to the uavision library.
#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uav/error.hpp"

namespace uav::io_detail {

/// Opens `path` with cv::FileStorage. YAML without the "%YAML:1.0" first line (as ASL/Kalibr
/// write it) is accepted. Every accessor throws Error{InvalidArgument} "<path>: field <F>: ..."
/// for a missing, mistyped or non-finite value; opening throws Error{Io} (missing, unreadable,
/// not YAML/XML/JSON, with the parser's line number).
class FieldReader {
 public:
  explicit FieldReader(const std::string& path);

  /// The fields of the map `field` (e.g. a Kalibr camchain's `cam0`), with errors naming
  /// "<field>.<name>". Throws when `field` is missing or not a map.
  FieldReader child(const std::string& field) const;

  const std::string& path() const { return path_; }
  bool has(const std::string& field) const;
  /// The first of `names` present, or "" when none is.
  std::string first_present(const std::vector<std::string>& names) const;

  /// A finite number.
  double real(const std::string& field) const;
  std::optional<double> optional_real(const std::string& field) const;
  /// An integer (a real with a fractional part is an error).
  int integer(const std::string& field) const;
  std::optional<int> optional_integer(const std::string& field) const;
  std::string text(const std::string& field) const;
  /// A flat sequence of finite numbers, e.g. [1, 2, 3].
  std::vector<double> numbers(const std::string& field) const;
  /// A rows x cols CV_64F matrix from an !!opencv-matrix, a {rows, cols, data} map (ASL) or a
  /// flat sequence of rows*cols numbers (row-major). rows or cols may be -1 (any); a vector
  /// (1xN or Nx1) requested as 1 x -1 accepts both orientations.
  cv::Mat matrix(const std::string& field, int rows, int cols) const;

  /// Throws Error{code} "<path>: field <field>: <what>".
  [[noreturn]] void fail(const std::string& field, const std::string& what,
                         ErrorCode code = ErrorCode::InvalidArgument) const;

 private:
  cv::FileNode node(const std::string& field) const;
  std::string path_;
  std::shared_ptr<cv::FileStorage> fs_;  // shared by the children, whose nodes live in it
  cv::FileNode root_;
  std::string prefix_;  // "cam0." for a child
};

/// "3x2" for a matrix's rows x cols.
std::string shape_of(const cv::Mat& m);

}  // namespace uav::io_detail
