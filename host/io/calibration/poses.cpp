// Pose files (TUM, EuRoC CSV), pose interpolation and conversions.
#include "uav/poses.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "calibration/calibration_fields.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

struct LineError {
  const std::string& path;
  int line;
  [[noreturn]] void operator()(const std::string& what) const {
    throw Error(ErrorCode::Io, path + ":" + std::to_string(line) + ": " + what);
  }
};

std::vector<std::string> split(const std::string& line, bool commas) {
  std::vector<std::string> out;
  if (commas) {
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto a = item.find_first_not_of(" \t\r");
      const auto b = item.find_last_not_of(" \t\r");
      out.push_back(a == std::string::npos ? "" : item.substr(a, b - a + 1));
    }
  } else {
    std::istringstream ss(line);
    std::string item;
    while (ss >> item) out.push_back(item);
  }
  return out;
}

double parse_number(const std::string& s, const LineError& err, int column) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != 0)
    err("column " + std::to_string(column) + ": '" + s + "' is not a number");
  if (!std::isfinite(v)) err("column " + std::to_string(column) + ": non-finite value '" + s + "'");
  return v;
}

// Normalises q (warning when it was far from unit); zero -> error.
Eigen::Quaterniond unit_quaternion(Eigen::Quaterniond q, const LineError& err,
                                   std::vector<std::string>* warnings) {
  const double n = q.norm();
  if (!(n > 1e-9)) err("zero quaternion");
  if (std::fabs(n - 1) > 1e-3 && warnings) {
    std::ostringstream w;
    w << err.path << ":" << err.line << ": quaternion norm " << n << " normalised to 1";
    warnings->push_back(w.str());
  }
  q.coeffs() /= n;
  return q;
}

template <typename ParseLine>
std::vector<Pose> read_lines(const std::string& path, ParseLine parse_line) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::Io, path + ": no such file");
  std::ifstream f(path);
  if (!f) throw Error(ErrorCode::Io, path + ": cannot open");
  std::vector<Pose> poses;
  std::string line;
  int number = 0;
  while (std::getline(f, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const LineError err{path, number};
    Pose p = parse_line(line, err);
    if (!poses.empty() && !(p.t > poses.back().t)) {
      std::ostringstream s;
      s << std::setprecision(17) << "timestamp " << p.t << " is not after the previous one ("
        << poses.back().t << ")";
      err(s.str());
    }
    poses.push_back(p);
  }
  if (poses.empty()) throw Error(ErrorCode::Io, path + ": no poses");
  return poses;
}

}  // namespace

std::vector<Pose> read_tum_trajectory(const std::string& path, std::vector<std::string>* warnings) {
  return read_lines(path, [&](const std::string& line, const LineError& err) {
    const auto cols = split(line, false);
    if (cols.size() != 8)
      err("expected 8 columns (timestamp tx ty tz qx qy qz qw), got " +
          std::to_string(cols.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parse_number(cols[i], err, i + 1);
    Pose p;
    p.t = v[0];
    p.p = Eigen::Vector3d(v[1], v[2], v[3]);
    p.q = unit_quaternion(Eigen::Quaterniond(v[7], v[4], v[5], v[6]), err, warnings);
    return p;
  });
}

std::vector<Pose> read_euroc_groundtruth(const std::string& path,
                                         std::vector<std::string>* warnings) {
  return read_lines(path, [&](const std::string& line, const LineError& err) {
    const auto cols = split(line, true);
    if (cols.size() < 8)
      err("expected at least 8 columns (time_ns,px,py,pz,qw,qx,qy,qz), got " +
          std::to_string(cols.size()));
    char* end = nullptr;
    errno = 0;
    const long long ns = std::strtoll(cols[0].c_str(), &end, 10);
    if (cols[0].empty() || *end != 0 || errno == ERANGE || ns < 0)
      err("column 1: '" + cols[0] + "' is not a timestamp in nanoseconds");
    double v[8];
    for (int i = 1; i < 8; ++i) v[i] = parse_number(cols[i], err, i + 1);
    Pose p;
    p.t = double(ns / 1000000000LL) + double(ns % 1000000000LL) * 1e-9;
    p.p = Eigen::Vector3d(v[1], v[2], v[3]);
    p.q = unit_quaternion(Eigen::Quaterniond(v[4], v[5], v[6], v[7]), err, warnings);
    return p;
  });
}

void write_tum_trajectory(const std::string& path, const std::vector<Pose>& poses) {
  std::ostringstream s;
  s << "# timestamp tx ty tz qx qy qz qw\n";
  for (const Pose& p : poses) {
    // As many decimals as a double holds at this magnitude (6 for EuRoC-like 1.4e9 s), max 9.
    const int digits = std::fabs(p.t) < 1 ? 1 : int(std::floor(std::log10(std::fabs(p.t)))) + 1;
    s << std::fixed << std::setprecision(std::clamp(16 - digits, 0, 9)) << p.t << std::defaultfloat
      << std::setprecision(9);
    s << " " << p.p.x() << " " << p.p.y() << " " << p.p.z() << " " << p.q.x() << " " << p.q.y()
      << " " << p.q.z() << " " << p.q.w() << "\n";
  }
  write_file(path, s.str());
}

std::optional<Pose> interpolate_pose(const std::vector<Pose>& traj, double t) {
  if (traj.empty() || !(t >= traj.front().t) || !(t <= traj.back().t)) return std::nullopt;
  auto hi = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const Pose& p, double v) { return p.t < v; });
  if (hi->t == t) return *hi;
  const Pose& a = *(hi - 1);
  const Pose& b = *hi;
  const double s = (t - a.t) / (b.t - a.t);
  Pose p;
  p.t = t;
  p.p = a.p + s * (b.p - a.p);
  p.q = a.q.slerp(s, b.q).normalized();
  return p;
}

Eigen::Isometry3d to_isometry(const Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = pose.q.normalized().toRotationMatrix();
  T.translation() = pose.p;
  return T;
}

Pose to_pose(double t, const Eigen::Isometry3d& T) {
  Pose p;
  p.t = t;
  p.p = T.translation();
  p.q = Eigen::Quaterniond(T.linear()).normalized();
  return p;
}

Eigen::Isometry3d read_euroc_T_BS(const std::string& sensor_yaml) {
  return io_detail::read_T_BS(io_detail::FieldReader(sensor_yaml));
}

}  // namespace uav
