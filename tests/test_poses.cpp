// Pose files and geometry: TUM and EuRoC readers (good, bad, real files), writing,
// interpolation, and EuRoC T_BS against the dataset's own camera poses.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/poses.hpp"

namespace uav {
namespace {

using testkit::expect_error;
using testkit::write_text_file;

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(PosesTum, ReadsCommentsBlankLinesAndNormalises) {
  const std::string dir = testkit::scratch_dir("tum_good");
  std::vector<std::string> warnings;
  const auto poses = read_tum_trajectory(write_text_file(dir, "t.txt",
                                                         "# timestamp tx ty tz qx qy qz qw\n"
                                                         "\n"
                                                         "1.0 0 0 0 0 0 0 1\n"
                                                         "  # indented comment\n"
                                                         "1.5\t1 2 3  0 0 0.70710678 0.70710678\r\n"
                                                         "2.0 4 5 6 0 0 0 2\n"),
                                         &warnings);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_DOUBLE_EQ(poses[1].t, 1.5);
  EXPECT_EQ(poses[1].p, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(poses[1].q.z(), std::sqrt(0.5), 1e-8);
  EXPECT_NEAR(poses[2].q.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(poses[2].q.w(), 1.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("t.txt:6"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("norm 2"), std::string::npos) << warnings[0];
}

TEST(PosesTum, BadLinesNameFileAndLine) {
  const std::string dir = testkit::scratch_dir("tum_bad");
  struct Case {
    std::string name, text;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases{
      {"columns", "# x\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", {"columns.txt:3", "8 columns", "7"}},
      {"word", "1 0 0 zero 0 0 0 1\n", {"word.txt:1", "column 4", "'zero'"}},
      {"nan", "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n", {"nan.txt:2", "non-finite"}},
      {"inf", "1 0 0 0 0 0 0 inf\n", {"inf.txt:1", "non-finite"}},
      {"zeroq", "1 0 0 0 0 0 0 0\n", {"zeroq.txt:1", "zero quaternion"}},
      {"order", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", {"order.txt:2", "not after"}},
      {"dup", "2 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n", {"dup.txt:2", "not after"}},
      {"empty", "# only a comment\n", {"empty.txt", "no poses"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    expect_error([&] { read_tum_trajectory(write_text_file(dir, c.name + ".txt", c.text)); },
                 ErrorCode::Io, c.parts);
  }
  expect_error([&] { read_tum_trajectory(dir + "/missing.txt"); }, ErrorCode::Io,
               {"missing.txt", "no such file"});
}

TEST(PosesTum, WriteReadRoundTrip) {
  const std::string dir = testkit::scratch_dir("tum_write");
  std::vector<Pose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t = 1403715273.262143 + 0.05 * i;
    poses[i].p = Eigen::Vector3d(0.1 * i, -0.2, 3.25);
    poses[i].q =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  write_tum_trajectory(dir + "/p.txt", poses);
  const auto r = read_tum_trajectory(dir + "/p.txt");
  ASSERT_EQ(r.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r[i].t, poses[i].t, 1e-6);
    EXPECT_LT((r[i].p - poses[i].p).norm(), 1e-8);
    EXPECT_LT(angle_between(r[i].q, poses[i].q), 1e-7);
  }
}

TEST(PosesInterpolation, LinearPositionAndSlerp) {
  std::vector<Pose> traj(2);
  traj[0].t = 10;
  traj[1].t = 12;
  traj[1].p = Eigen::Vector3d(2, -4, 6);
  traj[1].q = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  const auto mid = interpolate_pose(traj, 10.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_LT((mid->p - Eigen::Vector3d(0.5, -1, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->q).angle(), 0.25, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->q).axis().z(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(mid->t, 10.5);
  EXPECT_TRUE(interpolate_pose(traj, 10).has_value());
  EXPECT_TRUE(interpolate_pose(traj, 12).has_value());
  EXPECT_EQ(interpolate_pose(traj, 12)->p, traj[1].p);
  EXPECT_FALSE(interpolate_pose(traj, 9.999).has_value());
  EXPECT_FALSE(interpolate_pose(traj, 12.001).has_value());
  EXPECT_FALSE(interpolate_pose({}, 1).has_value());
  // q and -q are the same rotation: slerp takes the short way.
  traj[1].q.coeffs() *= -1;
  EXPECT_NEAR(Eigen::AngleAxisd(interpolate_pose(traj, 11)->q).angle(), 0.5, 1e-12);
}

TEST(PosesInterpolation, IsometryConversions) {
  Pose p;
  p.t = 3;
  p.p = Eigen::Vector3d(1, 2, 3);
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  const Eigen::Isometry3d T = to_isometry(p);
  EXPECT_LT((T * Eigen::Vector3d(0, 0, 1) - (p.p + p.q * Eigen::Vector3d(0, 0, 1))).norm(), 1e-12);
  const Pose back = to_pose(3, T);
  EXPECT_LT((back.p - p.p).norm(), 1e-15);
  EXPECT_LT(angle_between(back.q, p.q), 1e-12);
}

TEST(PosesEuroc, RealGroundTruthFilesAgree) {
  UAV_DATA_OR_SKIP(gt, "euroc_v1_01_easy/groundtruth");
  const auto euroc = read_euroc_groundtruth(gt + "/body_euroc.csv");
  const auto tum = read_tum_trajectory(gt + "/body_tum.txt");
  ASSERT_GT(euroc.size(), 100u);
  ASSERT_GT(tum.size(), 1000u);
  // First EuRoC row: 1403715273262142976,0.878895,2.1834,0.948427,0.069433,-0.824237,...
  EXPECT_NEAR(euroc[0].t, 1403715273.262142976, 1e-6);
  EXPECT_DOUBLE_EQ(euroc[0].p.x(), 0.878895);
  EXPECT_NEAR(euroc[0].q.w(), 0.069433, 1e-5);
  EXPECT_NEAR(euroc[0].q.x(), -0.824237, 1e-5);
  // First TUM row: the original EuRoC GT at 1403715274.30214.
  EXPECT_DOUBLE_EQ(tum[0].t, 1403715274.30214);
  EXPECT_DOUBLE_EQ(tum[0].p.y(), 2.142470);
  // Both describe the same flight (the recomputed GT differs by a few cm at most).
  const Pose& e = euroc[euroc.size() / 2];
  const auto t = interpolate_pose(tum, e.t);
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((t->p - e.p).norm(), 0.1);
}

TEST(PosesEuroc, TBSGivesTheDatasetCameraPoses) {
  UAV_DATA_OR_SKIP(clip, "euroc_v1_01_easy/clip");
  const Eigen::Isometry3d T_BS0 = read_euroc_T_BS(clip + "/mav0/cam0/sensor.yaml");
  const Eigen::Isometry3d T_BS1 = read_euroc_T_BS(clip + "/mav0/cam1/sensor.yaml");
  EXPECT_NEAR(T_BS0.translation().x(), -0.0216401454975, 1e-15);
  EXPECT_NEAR(T_BS0(1, 0), 0.999557249008, 1e-15);
  // gt_at_frames.csv: t_ns, gt_dt_ms, body (t, q xyzw), cam0 (t, q), cam1 (t, q).
  std::ifstream f(clip + "/gt_at_frames.csv");
  std::string line;
  int rows = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<double> v;
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
    ASSERT_EQ(v.size(), 23u);
    auto pose = [&](int k) {
      Pose p;
      p.p = Eigen::Vector3d(v[k], v[k + 1], v[k + 2]);
      p.q = Eigen::Quaterniond(v[k + 6], v[k + 3], v[k + 4], v[k + 5]).normalized();
      return to_isometry(p);
    };
    const Eigen::Isometry3d cam0 = pose(2) * T_BS0, cam1 = pose(2) * T_BS1;
    EXPECT_LT((cam0.translation() - pose(9).translation()).norm(), 5e-6);
    EXPECT_LT((cam1.translation() - pose(16).translation()).norm(), 5e-6);
    EXPECT_LT(Eigen::AngleAxisd(cam0.linear().transpose() * pose(9).linear()).angle(), 1e-5);
    ++rows;
  }
  EXPECT_GE(rows, 30);  // one row per clip frame (and one more)
  expect_error([&] { read_euroc_T_BS(clip + "/mav0/body.yaml"); }, ErrorCode::InvalidArgument,
               {"body.yaml", "field T_BS", "missing"});
}

TEST(PosesEuroc, BadCsvLines) {
  const std::string dir = testkit::scratch_dir("euroc_bad");
  expect_error(
      [&] { read_euroc_groundtruth(write_text_file(dir, "a.csv", "#h\n1,0,0,0,1,0,0\n")); },
      ErrorCode::Io, {"a.csv:2", "8 columns"});
  expect_error(
      [&] { read_euroc_groundtruth(write_text_file(dir, "b.csv", "1.5e9,0,0,0,1,0,0,0\n")); },
      ErrorCode::Io, {"b.csv:1", "nanoseconds"});
  expect_error(
      [&] { read_euroc_groundtruth(write_text_file(dir, "c.csv", "100,0,0,0,0,0,0,0\n")); },
      ErrorCode::Io, {"c.csv:1", "zero quaternion"});
  const auto ok = read_euroc_groundtruth(
      write_text_file(dir, "d.csv", "#t,px,py,pz,qw,qx,qy,qz\n1500000000,1,2,3,1,0,0,0,9,9\n"));
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_DOUBLE_EQ(ok[0].t, 1.5);
  EXPECT_DOUBLE_EQ(ok[0].q.w(), 1.0);
}

}  // namespace
}  // namespace uav
