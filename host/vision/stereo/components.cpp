// Connected components: foreground runs per row, union-find over runs that touch (8- or
// 4-connected), components renumbered by their first 2x2 block (8) or pixel (4), labels written
// run by run.
#include "stereo/components.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace uav::stereo {

namespace {

struct Run {
  int y, x0, x1;  // pixels [x0, x1) of row y
};

// Appends row y's foreground runs; skips 8 zero (or 8 0xff) bytes at a time.
void row_runs(const std::uint8_t* m, int w, int y, std::vector<Run>& runs) {
  int x = 0;
  while (x < w) {
    while (x + 8 <= w) {
      std::uint64_t v;
      std::memcpy(&v, m + x, 8);
      if (v) break;
      x += 8;
    }
    while (x < w && !m[x]) ++x;
    if (x >= w) break;
    const int x0 = x;
    while (x + 8 <= w) {
      std::uint64_t v;
      std::memcpy(&v, m + x, 8);
      if (v != ~std::uint64_t(0)) break;
      x += 8;
    }
    while (x < w && m[x]) ++x;
    runs.push_back({y, x0, x});
  }
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i) {
    parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    i = parent[std::size_t(i)];
  }
  return i;
}

int components(const cv::Mat& mask, const std::vector<int>* xs, const std::vector<int>* ys,
               bool four, cv::Mat& labels, std::vector<Component>& comps) {
  CV_Assert(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows;
  thread_local std::vector<Run> runs;
  thread_local std::vector<int> row_begin, parent, key, order, label_of;
  runs.clear();
  row_begin.assign(std::size_t(h) + 1, 0);
  for (int y = 0; y < h; ++y) {
    row_begin[std::size_t(y)] = int(runs.size());
    row_runs(mask.ptr<std::uint8_t>(y), w, y, runs);
  }
  row_begin[std::size_t(h)] = int(runs.size());
  const int nr = int(runs.size());
  parent.resize(std::size_t(nr));
  std::iota(parent.begin(), parent.end(), 0);
  // Runs of consecutive rows touch when [x0, x1) and [p.x0 - 1, p.x1 + 1) overlap (8), or
  // [p.x0, p.x1) (4).
  const int reach = four ? 0 : 1;
  for (int y = 1; y < h; ++y) {
    int p = row_begin[std::size_t(y) - 1];
    const int pe = row_begin[std::size_t(y)];
    for (int i = row_begin[std::size_t(y)]; i < row_begin[std::size_t(y) + 1]; ++i) {
      const Run& r = runs[std::size_t(i)];
      while (p < pe && runs[std::size_t(p)].x1 + reach <= r.x0) ++p;
      for (int q = p; q < pe && runs[std::size_t(q)].x0 < r.x1 + reach; ++q) {
        const int a = find_root(parent, i), b = find_root(parent, q);
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
      }
    }
  }
  // Pixel edges in the image numbered (identity unless scaled).
  auto ex = [&](int x) { return xs ? (*xs)[std::size_t(x)] : x; };
  auto ey = [&](int y) { return ys ? (*ys)[std::size_t(y)] : y; };
  // Roots, their first block ((y / 2) * blocks per row + x / 2, smallest over their runs), or
  // first pixel.
  const long bw = four ? ex(w) : (ex(w) + 1) / 2;
  const int cell = four ? 1 : 2;
  key.assign(std::size_t(nr), -1);
  order.clear();
  for (int i = 0; i < nr; ++i) {
    const int root = find_root(parent, i);
    const Run& r = runs[std::size_t(i)];
    const int k = int((ey(r.y) / cell) * bw + ex(r.x0) / cell);
    if (key[std::size_t(root)] < 0) {
      order.push_back(root);
      key[std::size_t(root)] = k;
    } else {
      key[std::size_t(root)] = std::min(key[std::size_t(root)], k);
    }
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return key[std::size_t(a)] < key[std::size_t(b)]; });
  label_of.assign(std::size_t(nr), 0);
  for (std::size_t j = 0; j < order.size(); ++j) label_of[std::size_t(order[j])] = int(j) + 1;
  const int n = int(order.size());
  comps.assign(std::size_t(n) + 1, Component{});
  labels.create(mask.size(), CV_32SC1);
  for (int y = 0; y < h; ++y) {
    int* l = labels.ptr<int>(y);
    int x = 0;
    for (int i = row_begin[std::size_t(y)]; i < row_begin[std::size_t(y) + 1]; ++i) {
      const Run& r = runs[std::size_t(i)];
      const int c = label_of[std::size_t(find_root(parent, i))];
      std::fill(l + x, l + r.x0, 0);
      std::fill(l + r.x0, l + r.x1, c);
      x = r.x1;
      Component& s = comps[std::size_t(c)];
      const cv::Rect run(ex(r.x0), ey(y), ex(r.x1) - ex(r.x0), ey(y + 1) - ey(y));
      s.box = s.area ? (s.box | run) : run;
      s.area += run.area();
      // Sums of the run's x and y (pixel blocks: each column once per row of the block).
      s.centroid.x += 0.5 * double(run.x + run.x + run.width - 1) * run.area();
      s.centroid.y += 0.5 * double(run.y + run.y + run.height - 1) * run.area();
    }
    std::fill(l + x, l + w, 0);
  }
  for (int c = 1; c <= n; ++c) comps[std::size_t(c)].centroid /= comps[std::size_t(c)].area;
  return n + 1;
}

}  // namespace

int connected_components(const cv::Mat& mask, cv::Mat& labels, std::vector<Component>& comps) {
  return components(mask, nullptr, nullptr, false, labels, comps);
}

int connected_components4(const cv::Mat& mask, cv::Mat& labels, std::vector<Component>& comps) {
  return components(mask, nullptr, nullptr, true, labels, comps);
}

int connected_components_scaled(const cv::Mat& mask, const std::vector<int>& xs,
                                const std::vector<int>& ys, cv::Mat& labels,
                                std::vector<Component>& comps) {
  CV_Assert(int(xs.size()) == mask.cols + 1 && int(ys.size()) == mask.rows + 1);
  return components(mask, &xs, &ys, false, labels, comps);
}

}  // namespace uav::stereo
