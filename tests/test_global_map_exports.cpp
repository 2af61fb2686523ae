// GlobalMap exports: top-down PNG, PLY of cell tops, OctoMap .bt (read back with OctoMap).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "map_test_helpers.hpp"
#include "support/cli_runner.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"

namespace uav {
namespace {

using testkit::Course;

GlobalMap surveyed_map(Course& course) {
  course.cylinders.push_back({{2, 1}, 0.5, 2.5});
  course.boxes.push_back({{-3, -3}, {-2.7, 3}, 0, 1.5});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 0}, 7, 10, stamp);
  return map;
}

int count_colour(const cv::Mat& img, cv::Vec3b c, int tol = 30) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol &&
           std::abs(p[2] - c[2]) <= tol;
    }
  return n;
}

TEST(GlobalMapExport, PngShowsCellsTrackPathAndScale) {
  Course course;
  const GlobalMap map = surveyed_map(course);
  GlobalMap::PngOptions o;
  o.pixels_per_cell = 3;
  o.track_world = {{-8, -8, 1.5}, {-4, -6, 1.5}, {0, -5, 1.5}};
  o.path_world = {{0, -5, 1.5}, {5, 0, 1.5}, {6, 6, 1.5}};
  const cv::Mat img = map.to_png(o);
  const int side = map.window_cells() * 3;
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, side);
  EXPECT_GT(img.rows, side);
  // Corner of the window: unknown, dark.
  EXPECT_EQ(img.at<cv::Vec3b>(1, 1), cv::Vec3b(40, 40, 40));
  EXPECT_GT(count_colour(img, {40, 220, 40}, 20), 100);  // path green
  EXPECT_GT(count_colour(img, {255, 140, 0}, 20), 50);   // track blue
  // The pillar at (2, 1): pixel of its cell is coloured (not grey).
  const cv::Point o0 = map.window_origin();
  const cv::Point c = map.cell_of({1.55, 1.0});  // on its surface
  const cv::Vec3b px =
      img.at<cv::Vec3b>((map.window_cells() - 1 - (c.y - o0.y)) * 3 + 1, (c.x - o0.x) * 3 + 1);
  EXPECT_FALSE(px[0] == px[1] && px[1] == px[2]) << px;
  EXPECT_THROW(map.to_png(GlobalMap::PngOptions{0, {}, {}, 5.0}), Error);
}

TEST(GlobalMapExport, PlyHoldsOneColouredPointPerCellTop) {
  Course course;
  const GlobalMap map = surveyed_map(course);
  const std::string dir = testkit::scratch_dir("global_map_ply");
  const std::string path = dir + "/map.ply";
  map.write_ply(path);
  std::ifstream f(path, std::ios::binary);
  std::string line, header;
  int count = -1;
  while (std::getline(f, line)) {
    header += line + "\n";
    if (line.rfind("element vertex ", 0) == 0) count = std::stoi(line.substr(15));
    if (line == "end_header") break;
  }
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  const cv::Mat h = map.height_grid();
  int expected = 0;
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c) expected += !std::isnan(h.at<float>(r, c));
  EXPECT_EQ(count, expected);
  EXPECT_GT(count, 100);
  EXPECT_EQ(std::filesystem::file_size(path), header.size() + 15u * count);
  // The highest point is the pillar's top.
  float best_z = -1e9f, bx = 0, by = 0;
  for (int i = 0; i < count; ++i) {
    char rec[15];
    f.read(rec, 15);
    float xyz[3];
    std::memcpy(xyz, rec, 12);
    if (xyz[2] > best_z) {
      best_z = xyz[2];
      bx = xyz[0];
      by = xyz[1];
    }
  }
  EXPECT_NEAR(best_z, 2.7, 1e-4);
  EXPECT_LT(std::hypot(bx - 2, by - 1), 0.5 + 0.3);
}

TEST(GlobalMapExport, OctomapBinaryTreeReadsBack) {
  Course course;
  const GlobalMap map = surveyed_map(course);
  const std::string path = testkit::scratch_dir("global_map_bt") + "/map.bt";
  map.write_octomap_bt(path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  EXPECT_NEAR(tree.getResolution(), 0.3, 1e-9);
  EXPECT_GT(tree.getNumLeafNodes(), 100u);
  auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* node = tree.search(x, y, z);
    return node && tree.isNodeOccupied(node);
  };
  EXPECT_TRUE(occupied(1.6, 1.0, 1.2));    // pillar surface (x = 1.5 .. 2.5)
  EXPECT_TRUE(occupied(-2.85, 0.0, 1.0));  // wall
  EXPECT_TRUE(occupied(-1.0, -5.0, 0.1) || occupied(-1.0, -5.0, -0.1));  // ground
  EXPECT_FALSE(occupied(-1.0, -5.0, 1.2));  // open space in the flight band
  EXPECT_FALSE(occupied(2.0, 1.0, 3.5));    // above the pillar
}

TEST(GlobalMapExport, WritesFailWithIoErrorNamingTheFile) {
  GlobalMap map;
  for (const char* name : {"/nonexistent-dir/x/map.ply", "/nonexistent-dir/x/map.bt"}) {
    const std::string path = name;
    try {
      if (path.back() == 'y')
        map.write_ply(path);
      else
        map.write_octomap_bt(path);
      ADD_FAILURE() << "no throw for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Io);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace uav
