// FieldReader: cv::FileStorage opened from memory (so a missing header can be added and parse
// errors can name the file and line), with strict typed field accessors.
#include "calibration/field_reader.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace uav::io_detail {

namespace {

std::string read_all(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::Io, path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::Io, path + ": is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorCode::Io, path + ": cannot open");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// OpenCV's parsers report "(<line>): <message>" in cv::Exception::func.
std::string parse_error_text(const cv::Exception& e, int line_offset) {
  int line = 0;
  int consumed = 0;
  if (std::sscanf(e.func.c_str(), "(%d): %n", &line, &consumed) == 1 && consumed > 0)
    return "line " + std::to_string(line - line_offset) + ": " + e.func.substr(consumed);
  return e.err.empty() ? std::string(e.what()) : e.err;
}

std::string describe_type(const cv::FileNode& n) {
  if (n.isNone()) return "nothing";
  if (n.isInt() || n.isReal()) return "a number";
  if (n.isString()) return "text '" + n.string() + "'";
  if (n.isSeq()) return "a sequence of " + std::to_string(n.size());
  if (n.isMap()) return "a map";
  return "an unknown node";
}

double number_of(const FieldReader& r, const std::string& field, const cv::FileNode& n) {
  if (!n.isInt() && !n.isReal()) r.fail(field, "expected a number, got " + describe_type(n));
  const double v = n.real();
  if (!std::isfinite(v)) r.fail(field, "expected a finite number, got " + std::to_string(v));
  return v;
}

std::vector<double> numbers_of(const FieldReader& r, const std::string& field,
                               const cv::FileNode& n) {
  if (!n.isSeq()) r.fail(field, "expected a sequence of numbers, got " + describe_type(n));
  std::vector<double> v;
  for (const auto& item : n) v.push_back(number_of(r, field, item));
  return v;
}

// PyYAML (Kalibr, ASL tools) writes a block sequence at its key's own indentation:
//   T_cn_cnm1:
//   - [1, 0, 0, 0]
// which OpenCV's YAML parser refuses. Indents such items under their key.
std::string indent_block_sequences(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  int key_indent = -1;    // indentation of the last "key:" line without a value
  bool shifting = false;  // inside a sequence at that key's indentation
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    bool shift = false;
    if (first != std::string::npos && line[first] != '#') {
      const int indent = int(first);
      if (shifting && indent > key_indent) {
        shift = true;  // the item's own continuation lines
      } else if (line[first] == '-' && indent == key_indent) {
        shift = shifting = true;
      } else {
        shifting = false;
        const std::size_t end = line.find_last_not_of(" \t\r");
        key_indent = line[end] == ':' ? indent : -1;
      }
    }
    out += (shift ? "  " : "") + line + "\n";
  }
  return out;
}

}  // namespace

FieldReader::FieldReader(const std::string& path)
    : path_(path), fs_(std::make_shared<cv::FileStorage>()) {
  std::string text = read_all(path);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw Error(ErrorCode::Io, path + ": empty file");
  int line_offset = 0;
  const char c = text[first];
  if (c != '<' && c != '{' && text.compare(first, 5, "%YAML") != 0) {
    text = "%YAML:1.0\n" + indent_block_sequences(text);  // ASL / Kalibr: no OpenCV header
    line_offset = 1;
  }
  try {
    fs_->open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw Error(ErrorCode::Io,
                path + ": not a valid YAML/XML/JSON file: " + parse_error_text(e, line_offset));
  } catch (const std::exception& e) {
    // OpenCV's parsers let standard exceptions through on some malformed input
    // (std::length_error from a garbled multi-line value).
    throw Error(ErrorCode::Io, path + ": not a valid YAML/XML/JSON file (" + e.what() + ")");
  }
  if (!fs_->isOpened()) throw Error(ErrorCode::Io, path + ": not a valid YAML/XML/JSON file");
  root_ = fs_->root();
  if (!root_.isMap()) throw Error(ErrorCode::Io, path + ": top level is not a map of fields");
}

FieldReader FieldReader::child(const std::string& field) const {
  const cv::FileNode n = node(field);
  if (!n.isMap()) fail(field, "expected a map of fields, got " + describe_type(n));
  FieldReader c = *this;
  c.root_ = n;
  c.prefix_ = prefix_ + field + ".";
  return c;
}

void FieldReader::fail(const std::string& field, const std::string& what, ErrorCode code) const {
  throw Error(code, path_ + ": field " + prefix_ + field + ": " + what);
}

cv::FileNode FieldReader::node(const std::string& field) const {
  cv::FileNode n = root_[field];
  if (n.isNone()) fail(field, "missing");
  return n;
}

bool FieldReader::has(const std::string& field) const {
  return !root_[field].isNone();
}

std::string FieldReader::first_present(const std::vector<std::string>& names) const {
  for (const auto& n : names)
    if (has(n)) return n;
  return "";
}

double FieldReader::real(const std::string& field) const {
  return number_of(*this, field, node(field));
}

std::optional<double> FieldReader::optional_real(const std::string& field) const {
  if (!has(field)) return std::nullopt;
  return real(field);
}

int FieldReader::integer(const std::string& field) const {
  const double v = real(field);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    fail(field, "expected an integer, got " + std::to_string(v));
  return static_cast<int>(v);
}

std::optional<int> FieldReader::optional_integer(const std::string& field) const {
  if (!has(field)) return std::nullopt;
  return integer(field);
}

std::string FieldReader::text(const std::string& field) const {
  cv::FileNode n = node(field);
  if (!n.isString()) fail(field, "expected text, got " + describe_type(n));
  return n.string();
}

std::vector<double> FieldReader::numbers(const std::string& field) const {
  return numbers_of(*this, field, node(field));
}

cv::Mat FieldReader::matrix(const std::string& field, int rows, int cols) const {
  cv::FileNode n = node(field);
  cv::Mat m;
  if (n.isMap() && !n["data"].isNone() && n["dt"].isNone()) {
    // ASL layout: {rows: R, cols: C, data: [...]}, row-major.
    const cv::FileNode r = n["rows"], c = n["cols"];
    if (r.isNone() || c.isNone()) fail(field, "map needs rows, cols and data");
    const double rv = number_of(*this, field + ".rows", r);
    const double cols_v = number_of(*this, field + ".cols", c);
    const std::vector<double> data = numbers_of(*this, field + ".data", n["data"]);
    if (rv < 1 || cols_v < 1 || rv * cols_v != double(data.size()))
      fail(field, "rows x cols = " + std::to_string(int(rv)) + "x" + std::to_string(int(cols_v)) +
                      " does not match " + std::to_string(data.size()) + " data values");
    m = cv::Mat(data, true).reshape(1, int(rv));
  } else if (n.isMap()) {
    // OpenCV allocates rows x cols before reading data: check both against the data first.
    const cv::FileNode r = n["rows"], c = n["cols"], d = n["data"];
    if (!r.isNone() && !c.isNone()) {
      const double rv = number_of(*this, field + ".rows", r);
      const double cols_v = number_of(*this, field + ".cols", c);
      if (rv < 0 || cols_v < 0 || rv != std::floor(rv) || cols_v != std::floor(cols_v))
        fail(field, "rows and cols must be non-negative integers");
      if (!d.isSeq() || rv * cols_v > double(d.size()))
        fail(field, "rows x cols = " + std::to_string(int(rv)) + "x" + std::to_string(int(cols_v)) +
                        " needs that many data values, got " +
                        (d.isSeq() ? std::to_string(d.size()) : describe_type(d)));
    }
    try {
      n >> m;
    } catch (const cv::Exception& e) {
      fail(field, std::string("not a matrix (") + e.err + ")");
    } catch (const std::exception& e) {
      fail(field, std::string("not a matrix (") + e.what() + ")");
    }
    if (m.empty() && n["rows"].isNone())
      fail(field, "not a matrix (needs rows, cols, dt and data)");
    if (!m.empty()) m.convertTo(m, CV_64F);
  } else if (n.isSeq() && n.size() > 0 && n[0].isSeq()) {
    // A sequence of rows (Kalibr's T_cn_cnm1: [[...], [...], ...]).
    std::vector<double> data;
    std::size_t width = 0;
    for (const auto& row : n) {
      const std::vector<double> v = numbers_of(*this, field, row);
      if (width && v.size() != width)
        fail(field, "rows of different lengths (" + std::to_string(width) + " and " +
                        std::to_string(v.size()) + ")");
      width = v.size();
      data.insert(data.end(), v.begin(), v.end());
    }
    m = cv::Mat(data, true).reshape(1, int(n.size()));
  } else if (n.isSeq()) {
    const std::vector<double> data = numbers_of(*this, field, n);
    if (data.empty()) {
      m = cv::Mat(0, 0, CV_64F);
    } else if (rows > 0 && cols > 0) {
      if (int(data.size()) != rows * cols)
        fail(field, "expected " + std::to_string(rows * cols) + " numbers (a " +
                        std::to_string(rows) + "x" + std::to_string(cols) + " matrix), got " +
                        std::to_string(data.size()));
      m = cv::Mat(data, true).reshape(1, rows);
    } else {
      m = cv::Mat(data, true).reshape(1, 1);
    }
  } else {
    fail(field, "expected a matrix, got " + describe_type(n));
  }
  const bool vector_request = rows == 1 && cols < 0;
  if (m.empty()) {
    if (!vector_request)
      fail(field, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                      " matrix, got an empty one");
    return cv::Mat(0, 0, CV_64F);
  }
  if (m.channels() != 1) m = m.reshape(1, m.rows);
  if (vector_request && m.cols == 1) m = m.reshape(1, 1);
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols)) {
    const std::string want = (rows > 0 ? std::to_string(rows) : std::string("N")) + "x" +
                             (cols > 0 ? std::to_string(cols) : std::string("N"));
    fail(field, "expected a " + want + " matrix, got " + shape_of(m));
  }
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      if (!std::isfinite(m.at<double>(y, x)))
        fail(field, "non-finite value at (" + std::to_string(y) + ", " + std::to_string(x) + ")");
  return m;
}

std::string shape_of(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

}  // namespace uav::io_detail
