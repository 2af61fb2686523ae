// Band obstacles: components -> depth layers -> components per layer -> merge -> stats.
#include "stereo/band_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "fallback/morphology.hpp"
#include "stereo/components.hpp"
#include "stereo/depth_labels.hpp"
#include "stereo/depth_percentile.hpp"
#include "stereo/edge_surfaces.hpp"
#include "uav/morphology.hpp"
#include "util/parallel.hpp"

namespace uav::stereo {

namespace {

// The closing that joins a segment's holes without depth: 7 x 7, a reach of 3 px (the margin
// the segment and component boxes are grown by).
const MorphParams kClose7 = [] {
  MorphParams m;
  m.op = MorphOp::Close;
  m.ksize = 7;
  return m;
}();

struct Part {
  cv::Mat mask;  // CV_8UC1 over roi
  cv::Rect roi;  // where mask lies in the image
  cv::Rect box;  // bounding box of the part's pixels (inside roi)
  double median_z = 0;
  int area = 0;
  int surface = 0;  // the surface label most of its pixels carry (0 = none or unknown)
  // Depths of its pixels (any order: only percentiles are read). Wherever they change,
  // median_z = percentile(zs, 0.5) follows, which leaves them partitioned at the median.
  std::vector<float> zs;
};

// percentile(v, q) for q <= 0.5 of depths partitioned at their median (Part::zs): the values
// up to the median's index are the smallest ones, so the search stays among them.
double percentile_below_median(std::vector<float>& v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = percentile_index(v.size(), q), m = percentile_index(v.size(), 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.begin() + m + 1);
  return v[k];
}

// Depths of the part's pixels inside its box, in raster order.
std::vector<float> depths_in(const Part& part, const cv::Mat& depth, float z_max) {
  std::vector<float> out;
  const cv::Rect& box = part.box;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uchar* m = part.mask.ptr<uchar>(y - part.roi.y);
    const float* z = depth.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x)
      if (m[x - part.roi.x] && z[x] > 0 && z[x] < z_max) out.push_back(z[x]);
  }
  return out;
}

// The union of two parts' masks over the union of their rois; `shared` counts the pixels
// set in both.
cv::Mat merged_mask(const Part& a, const Part& b, const cv::Rect& roi, int& shared) {
  cv::Mat m = cv::Mat::zeros(roi.size(), CV_8UC1);
  a.mask.copyTo(m(a.roi - roi.tl()));
  cv::Mat mb = m(b.roi - roi.tl());
  shared = 0;
  for (int y = 0; y < mb.rows; ++y) {
    uchar* o = mb.ptr<uchar>(y);
    const uchar* q = b.mask.ptr<uchar>(y);
    for (int x = 0; x < mb.cols; ++x) {
      shared += (o[x] != 0) & (q[x] != 0);
      o[x] |= q[x];
    }
  }
  return m;
}

// True when the space between two boxes (side by side or one above the other) is mostly
// covered by something nearer than both: one obstacle seen on both sides of an occluder.
bool occluded_between(const cv::Rect& a, const cv::Rect& b, const cv::Mat& depth, double z) {
  cv::Rect gap;
  const int y0 = std::max(a.y, b.y), y1 = std::min(a.y + a.height, b.y + b.height);
  const int x0 = std::max(a.x, b.x), x1 = std::min(a.x + a.width, b.x + b.width);
  if (y1 > y0) {
    const cv::Rect& l = a.x < b.x ? a : b;
    const cv::Rect& r = a.x < b.x ? b : a;
    gap = cv::Rect(l.x + l.width, y0, r.x - (l.x + l.width), y1 - y0);
  } else if (x1 > x0) {
    const cv::Rect& t = a.y < b.y ? a : b;
    const cv::Rect& u = a.y < b.y ? b : a;
    gap = cv::Rect(x0, t.y + t.height, x1 - x0, u.y - (t.y + t.height));
  } else {
    return false;
  }
  if (gap.width <= 0 || gap.height <= 0) return false;
  int nearer = 0, seen = 0;
  for (int y = gap.y; y < gap.y + gap.height; y += 2) {
    const float* row = depth.ptr<float>(y);
    for (int x = gap.x; x < gap.x + gap.width; x += 2) {
      ++seen;
      if (row[x] > 0 && row[x] < z * 0.9) ++nearer;
    }
  }
  return seen > 0 && nearer >= 0.6 * seen;
}

// Gap between two boxes in pixels (0 when they overlap or touch).
int box_gap(const cv::Rect& a, const cv::Rect& b) {
  const int gx = std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
  const int gy = std::max({0, b.y - (a.y + a.height), a.y - (b.y + b.height)});
  return std::max(gx, gy);
}

// The surface label most of the part's labelled pixels carry, when it holds at least half.
int majority_surface(const Part& part, const cv::Mat& surfaces) {
  if (surfaces.empty()) return 0;
  std::vector<std::pair<int, int>> counts;  // label, count (few labels per part)
  int total = 0;
  std::size_t last = 0;  // the entry of the previous pixel's label
  const cv::Rect& box = part.box;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uchar* m = part.mask.ptr<uchar>(y - part.roi.y);
    const int* l = surfaces.ptr<int>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!m[x - part.roi.x] || !l[x]) continue;
      ++total;
      if (last < counts.size() && counts[last].first == l[x]) {  // runs of one label
        ++counts[last].second;
        continue;
      }
      auto it = std::find_if(counts.begin(), counts.end(),
                             [&](const std::pair<int, int>& c) { return c.first == l[x]; });
      if (it == counts.end()) {
        counts.push_back({l[x], 1});
        last = counts.size() - 1;
      } else {
        ++it->second;
        last = std::size_t(it - counts.begin());
      }
    }
  }
  if (counts.empty()) return 0;
  const auto best = *std::max_element(
      counts.begin(), counts.end(), [](const std::pair<int, int>& a, const std::pair<int, int>& b) {
        return a.second < b.second;
      });
  return 2 * best.second >= total ? best.first : 0;
}

}  // namespace

std::vector<std::pair<double, double>> depth_layers(std::vector<float> depths, double split_ratio) {
  std::vector<std::pair<double, double>> layers;
  if (depths.empty()) return layers;
  std::sort(depths.begin(), depths.end());
  const double lo = std::log(std::max(depths.front(), 1e-3f));
  const double hi = std::log(std::max(depths.back(), 1e-3f));
  constexpr double kBin = 0.02;  // 2 % of depth per bin
  const int n = std::max(1, int((hi - lo) / kBin) + 1);
  std::vector<double> hist(n, 0.0);
  for (float z : depths) hist[std::min(n - 1, int((std::log(std::max(z, 1e-3f)) - lo) / kBin))]++;
  // Smooth with [1 2 1] / 4 so single empty bins do not split.
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i)
    s[i] = (hist[std::max(i - 1, 0)] + 2 * hist[i] + hist[std::min(i + 1, n - 1)]) / 4.0;
  const double peak = *std::max_element(s.begin(), s.end());
  // Cut at valleys: a run of at least two bins (4 % of depth) below 5 % of the peak, with real
  // mass (>= 3 % of the points) on both sides whose medians differ by more than split_ratio.
  std::vector<int> cuts;
  const double total = double(depths.size());
  std::size_t left_begin = 0;  // first depth of the current layer (index into sorted depths)
  for (int i = 0; i < n;) {
    if (s[i] >= 0.05 * peak) {
      ++i;
      continue;
    }
    int j = i;
    while (j < n && s[j] < 0.05 * peak) ++j;
    const int c = (i + j) / 2;
    const float edge = float(std::exp(lo + c * kBin));
    const std::size_t split = std::lower_bound(depths.begin(), depths.end(), edge) - depths.begin();
    const double left_mass = double(split - left_begin), right_mass = total - double(split);
    if (j - i >= 2 && j < n && left_mass >= 0.03 * total && right_mass >= 0.03 * total) {
      const double left_median = depths[left_begin + (split - left_begin) / 2];
      const double right_median = depths[split + (depths.size() - split) / 2];
      if (right_median > left_median * (1.0 + split_ratio)) {
        cuts.push_back(c);
        left_begin = split;
      }
    }
    i = j;
  }
  double start = 0;
  for (int c : cuts) {
    const double edge = std::exp(lo + c * kBin);
    layers.push_back({start, edge});
    start = edge;
  }
  layers.push_back({start, std::numeric_limits<double>::infinity()});
  return layers;
}

namespace {

// Depth-continuous segments of `region` inside `box`: 4-neighbours join when their depths
// differ by at most `step` (relative). A surface that recedes smoothly stays one segment; a
// jump (an obstacle in front of another) separates them.
int depth_segments(const cv::Mat& region, const cv::Mat& depth, const cv::Rect& box,
                   const cv::Rect& ext, double step, float z_max, cv::Mat& labels,
                   std::vector<int>& parent) {
  auto near = [&](float a, float b) { return std::abs(a - b) <= step * std::min(a, b); };
  return label_depth_segments(region, depth, box, ext, z_max, near, labels, parent);
}

// The parts of region i of `labels` (a component of the band mask with box `box`): its
// depth-continuous segments, each closed so that holes without depth join it. Scratch is the
// calling thread's.
std::vector<Part> region_parts(const cv::Mat& labels, int i, const cv::Rect& box,
                               const cv::Mat& depth, const BandObstacleParams& p,
                               const cv::Mat& surfaces) {
  thread_local cv::Mat region, seg;
  thread_local std::vector<int> parent;
  std::vector<Part> parts;
  const float z_max = float(p.band_m);
  const cv::Rect image(0, 0, labels.cols, labels.rows);
  // Layers may be smaller than the whole region, but not smaller than half the minimum.
  const int min_part = std::max(1, int(p.min_area_px * 0.5));
  // The component's pixels over its box grown by the closing's reach (zero outside box).
  const cv::Rect ext = (box + cv::Size(6, 6) - cv::Point(3, 3)) & image;
  region.create(ext.size(), CV_8UC1);
  region.setTo(0);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* r = region.ptr<uchar>(y - ext.y);
    for (int x = box.x; x < box.x + box.width; ++x) r[x - ext.x] = l[x] == i ? 255 : 0;
  }
  // Depth-continuous segments, then closed so that holes without depth join them. Areas
  // and boxes first, so that only segments big enough cost a mask.
  const int nseg = depth_segments(region, depth, box, ext, 0.04, z_max, seg, parent);
  std::vector<int> seg_area(nseg + 1, 0);
  std::vector<cv::Rect> seg_box(nseg + 1);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* l = seg.ptr<int>(y - ext.y);
    for (int x = box.x; x < box.x + box.width; ++x)
      if (const int s = l[x - ext.x]) {
        seg_box[s] = seg_area[s]++ ? (seg_box[s] | cv::Rect(x, y, 1, 1)) : cv::Rect(x, y, 1, 1);
      }
  }
  for (int j = 1; j <= nseg; ++j) {
    if (seg_area[j] < std::max(8, min_part / 4)) continue;
    // Work inside the segment's box grown by the closing's reach.
    const cv::Rect roi = (seg_box[j] + cv::Size(6, 6) - cv::Point(3, 3)) & image;
    const cv::Rect at = roi - ext.tl();
    // Closing with the project's morphology, on the CPU twin: segment-sized images, where
    // a device launch per segment would cost more than the work.
    const cv::Mat segment = (seg(at) == j);
    cv::Mat local(segment.size(), CV_8UC1);  // the twin writes into an allocated image
    fallback::morphology(segment, local, kClose7);
    local &= region(at);
    Part part;
    part.mask = local;
    part.roi = roi;
    part.box = cv::boundingRect(local) + roi.tl();
    part.zs = depths_in(part, depth, z_max);
    if (part.zs.empty()) continue;
    part.median_z = percentile(part.zs, 0.5);
    part.area = cv::countNonZero(local);
    part.surface = majority_surface(part, surfaces);
    parts.push_back(std::move(part));
  }
  return parts;
}

// Parts on surfaces at the band's far edge (edge_verdict): a surface read inside it becomes
// one part holding all its pixels (its fragments and the pieces read just beyond the edge),
// the parts of one read beyond it are dropped. Other parts are left as they are.
void judge_edge_surfaces(std::vector<Part>& parts, const cv::Mat& depth, const cv::Mat& surfaces,
                         const BandObstacleParams& p) {
  if (surfaces.empty() || p.edge_tolerance <= 0) return;
  std::vector<int> labels;
  for (const Part& part : parts)
    if (part.surface && part.median_z >= p.band_m / (1.0 + p.edge_tolerance) &&
        std::find(labels.begin(), labels.end(), part.surface) == labels.end())
      labels.push_back(part.surface);
  if (labels.empty()) return;
  std::vector<SurfaceDepths> found = surface_depths(surfaces, depth, labels);
  const cv::Rect image(0, 0, depth.cols, depth.rows);
  for (SurfaceDepths& s : found) {
    std::vector<float> zs = s.zs;
    const EdgeVerdict verdict = edge_verdict(zs, p.band_m, p.edge_tolerance);
    if (verdict == EdgeVerdict::Apart) continue;
    auto on_it = [&](const Part& part) { return part.surface == s.label; };
    const auto first = std::find_if(parts.begin(), parts.end(), on_it);
    if (verdict == EdgeVerdict::Inside) {
      // The surface's pixels and its parts' (closed) masks, in one part at the first's place.
      cv::Rect roi = s.box;
      for (const Part& part : parts)
        if (on_it(part)) roi |= part.roi;
      roi &= image;
      cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8UC1);
      for (const Part& part : parts)
        if (on_it(part)) {
          cv::Mat at = mask(part.roi - roi.tl());
          at |= part.mask;
        }
      for (int y = s.box.y; y < s.box.y + s.box.height; ++y) {
        const int* l = surfaces.ptr<int>(y);
        const float* z = depth.ptr<float>(y);
        uchar* m = mask.ptr<uchar>(y - roi.y) - roi.x;
        for (int x = s.box.x; x < s.box.x + s.box.width; ++x)
          if (l[x] == s.label && z[x] > 0) m[x] = 255;
      }
      Part whole;
      whole.mask = mask;
      whole.roi = roi;
      whole.box = cv::boundingRect(mask) + roi.tl();
      whole.zs = depths_in(whole, depth, std::numeric_limits<float>::infinity());
      whole.median_z = percentile(whole.zs, 0.5);
      whole.area = cv::countNonZero(mask);
      whole.surface = s.label;
      *first = std::move(whole);
    }
    // The surface's other parts go (all of them when it is beyond the edge).
    const std::size_t keep =
        verdict == EdgeVerdict::Inside ? std::size_t(first - parts.begin()) : parts.size();
    std::size_t to = 0;
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (i == keep || !on_it(parts[i])) {
        if (to != i) parts[to] = std::move(parts[i]);
        ++to;
      }
    parts.resize(to);
  }
}

// One band's obstacles from its regions' parts (in region order): fragments merged, small
// ones dropped, statistics and contours; `kept` receives their mask.
std::vector<StereoObstacle> obstacles_of_parts(std::vector<Part> parts, const cv::Mat& depth,
                                               const cv::Mat& full_depth, const Pinhole& cam,
                                               const BandObstacleParams& p, cv::Mat& kept,
                                               const cv::Mat& surfaces) {
  const float z_max = float(p.band_m);
  judge_edge_surfaces(parts, depth, surfaces, p);
  // Merge fragments of one layer: similar median depth and boxes within the metric gap.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < parts.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < parts.size() && !merged; ++b) {
        const double za = parts[a].median_z, zb = parts[b].median_z;
        const double gap_px = cam.fx * p.merge_gap_m / std::min(za, zb);
        const int gap = box_gap(parts[a].box, parts[b].box);
        const bool one_surface = parts[a].surface && parts[a].surface == parts[b].surface &&
                                 gap <= 3 * gap_px &&
                                 std::max(za, zb) <= std::min(za, zb) * (1.0 + 2 * p.split_ratio);
        if (!one_surface) {
          if (std::max(za, zb) > std::min(za, zb) * (1.0 + p.split_ratio)) continue;
          // Apart, they are one obstacle only when something nearer covers the space between
          // them and their depths agree as the two sides of one surface do (within half the
          // split ratio: a fragment of an obstacle behind, beside the occluder, differs more).
          if (gap > gap_px &&
              (std::max(za, zb) > std::min(za, zb) * (1.0 + 0.5 * p.split_ratio) ||
               !occluded_between(parts[a].box, parts[b].box, full_depth, std::min(za, zb))))
            continue;
        }
        const cv::Rect roi = parts[a].roi | parts[b].roi;
        int shared = 0;
        parts[a].mask = merged_mask(parts[a], parts[b], roi, shared);
        parts[a].roi = roi;
        parts[a].box |= parts[b].box;
        parts[a].area += parts[b].area;
        // Disjoint masks: the union's depths are the two parts' (only percentiles are read).
        if (shared == 0)
          parts[a].zs.insert(parts[a].zs.end(), parts[b].zs.begin(), parts[b].zs.end());
        else
          parts[a].zs = depths_in(parts[a], depth, z_max);
        parts[a].median_z = percentile(parts[a].zs, 0.5);
        if (parts[a].surface != parts[b].surface)
          parts[a].surface = majority_surface(parts[a], surfaces);
        parts.erase(parts.begin() + b);
        merged = true;
      }
  }
  // Each kept part's statistics and contour on its own (a far band's few large parts are most
  // of its work), then their masks into `kept` and the obstacles in part order.
  std::vector<StereoObstacle> found(parts.size());
  auto describe = [&](Part& part, StereoObstacle& o) {
    o.bbox_px = part.box;
    o.area_px = part.area;
    o.median_distance_m = part.median_z;
    o.min_distance_m = percentile_below_median(part.zs, 0.02);
    cv::Vec3d sum(0, 0, 0);
    int count = 0;
    // cam.ray(x, y) * z, its column and row factors divided once.
    thread_local std::vector<double> ray_x;
    ray_x.resize(std::size_t(part.box.width));
    for (int i = 0; i < part.box.width; ++i)
      ray_x[std::size_t(i)] = (part.box.x + i - cam.cx) / cam.fx;
    for (int y = part.box.y; y < part.box.y + part.box.height; ++y) {
      const uchar* m = part.mask.ptr<uchar>(y - part.roi.y) - part.roi.x;
      const float* z = depth.ptr<float>(y);
      const double ray_y = (y - cam.cy) / cam.fy;
      for (int x = part.box.x; x < part.box.x + part.box.width; ++x)
        if (m[x] && z[x] > 0 && z[x] < z_max) {
          const double zx = double(z[x]);
          sum += cv::Vec3d(ray_x[std::size_t(x - part.box.x)] * zx, ray_y * zx, 1.0 * zx);
          ++count;
        }
    }
    o.centroid_m = count ? sum / double(count) : cv::Vec3d(0, 0, 0);
    o.size_m = {part.box.width * o.median_distance_m / cam.fx,
                part.box.height * o.median_distance_m / cam.fy};
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(part.mask(part.box - part.roi.tl()).clone(), contours, cv::RETR_EXTERNAL,
                     cv::CHAIN_APPROX_SIMPLE, part.box.tl());
    if (!contours.empty())
      o.contour = *std::max_element(contours.begin(), contours.end(),
                                    [](auto& a, auto& b) { return a.size() < b.size(); });
  };
  // The metric minimum is for what is seen whole; a part the view cuts on two opposite sides
  // (a near pole from the top of the image to its bottom) is larger than what it shows.
  auto big_enough = [&](const Part& part) {
    if (part.area < p.min_area_px) return false;
    const cv::Rect& b = part.box;
    const double z = part.median_z;
    const bool tall = b.y == 0 && b.y + b.height == depth.rows;
    const bool wide = b.x == 0 && b.x + b.width == depth.cols;
    if ((tall && b.width * z >= p.min_cut_width_m * cam.fx) ||
        (wide && b.height * z >= p.min_cut_width_m * cam.fy))
      return true;
    return part.area * z * z >= p.min_area_m2 * cam.fx * cam.fy;
  };
  util::parallel_bands(int(parts.size()), int(parts.size()), [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i)
      if (big_enough(parts[std::size_t(i)])) describe(parts[std::size_t(i)], found[std::size_t(i)]);
  });
  std::vector<StereoObstacle> out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!big_enough(parts[i])) continue;
    cv::Mat kept_roi = kept(parts[i].roi);
    kept_roi |= parts[i].mask;
    out.push_back(std::move(found[i]));
  }
  // Deterministic order: nearest first, then left to right.
  std::sort(out.begin(), out.end(), [](const StereoObstacle& a, const StereoObstacle& b) {
    if (a.median_distance_m != b.median_distance_m)
      return a.median_distance_m < b.median_distance_m;
    return a.bbox_px.x < b.bbox_px.x;
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].id = int(i) + 1;
  return out;
}

}  // namespace

std::vector<std::vector<StereoObstacle>> band_obstacles_of_bands(
    const std::vector<cv::Mat>& masks, const std::vector<BandObstacleParams>& params,
    const cv::Mat& depth, const cv::Mat& full_depth, const Pinhole& cam, std::vector<cv::Mat>& kept,
    const cv::Mat& surfaces,
    const std::function<void(int, std::vector<StereoObstacle>&, const cv::Mat&)>& then) {
  CV_Assert(masks.size() == params.size());
  const std::size_t nb = masks.size();
  // Each band's regions (scratch reused between frames: no page faults), then one task per
  // region over every band (a far band holds most of the work), then one per band.
  // (Named by references: a lambda run on another thread would see that thread's own.)
  thread_local std::vector<cv::Mat> labels_kept;
  thread_local std::vector<std::vector<Component>> comps_kept;
  std::vector<cv::Mat>& labels = labels_kept;
  std::vector<std::vector<Component>>& comps = comps_kept;
  labels.resize(nb);
  comps.resize(nb);
  struct Region {
    std::size_t band;
    int label;
  };
  std::vector<Region> regions;
  kept.resize(nb);
  std::vector<int> count(nb, 0);
  util::parallel_bands(int(nb), int(nb), [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      kept[std::size_t(b)] = cv::Mat::zeros(masks[std::size_t(b)].size(), CV_8UC1);
      count[std::size_t(b)] = connected_components(masks[std::size_t(b)], labels[std::size_t(b)],
                                                   comps[std::size_t(b)]);
    }
  });
  for (std::size_t b = 0; b < nb; ++b)
    for (int i = 1; i < count[b]; ++i)
      if (comps[b][std::size_t(i)].area >= params[b].min_area_px) regions.push_back({b, i});
  std::vector<std::vector<Part>> parts_of(regions.size());
  util::parallel_bands(int(regions.size()), int(regions.size()), [&](int r0, int r1) {
    for (int r = r0; r < r1; ++r) {
      const Region& g = regions[std::size_t(r)];
      parts_of[std::size_t(r)] =
          region_parts(labels[g.band], g.label, comps[g.band][std::size_t(g.label)].box, depth,
                       params[g.band], surfaces);
    }
  });
  std::vector<std::vector<StereoObstacle>> out(nb);
  util::parallel_bands(int(nb), int(nb), [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      std::vector<Part> parts;
      for (std::size_t r = 0; r < regions.size(); ++r)
        if (regions[r].band == std::size_t(b))
          for (Part& part : parts_of[r]) parts.push_back(std::move(part));
      out[std::size_t(b)] =
          obstacles_of_parts(std::move(parts), depth, full_depth, cam, params[std::size_t(b)],
                             kept[std::size_t(b)], surfaces);
      if (then) then(b, out[std::size_t(b)], kept[std::size_t(b)]);
    }
  });
  return out;
}

std::vector<StereoObstacle> band_obstacles(const cv::Mat& mask, const cv::Mat& depth,
                                           const cv::Mat& full_depth, const Pinhole& cam,
                                           const BandObstacleParams& p, cv::Mat& kept,
                                           const cv::Mat& surfaces) {
  std::vector<cv::Mat> kept_one;
  auto out = band_obstacles_of_bands({mask}, {p}, depth, full_depth, cam, kept_one, surfaces);
  kept = kept_one[0];
  return std::move(out[0]);
}

cv::Mat surface_labels(const cv::Mat& depth, double step) {
  const cv::Rect all(0, 0, depth.cols, depth.rows);
  cv::Mat labels;
  std::vector<int> parent;
  depth_segments(cv::Mat(), depth, all, all, step, std::numeric_limits<float>::infinity(), labels,
                 parent);
  return labels;
}

}  // namespace uav::stereo
