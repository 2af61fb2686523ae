// 8- and 4-connected components of a binary mask by runs and union-find, numbered as OpenCV
// does, on the calling thread (cv::connectedComponentsWithStats hands its stripes to OpenCV's
// own thread pool).
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::stereo {

/// Size of one connected component.
struct Component {
  cv::Rect box;          ///< bounding box, pixels
  int area = 0;          ///< pixel count
  cv::Point2d centroid;  ///< mean x and y of its pixels
};

/// 8-connected components of `mask` (CV_8UC1, nonzero = foreground). `labels` receives
/// CV_32SC1 labels (0 = background, components 1..n) and `comps` n + 1 entries (entry 0 is the
/// background and left empty). Components are numbered in the order of the first 2x2 pixel
/// block (blocks in raster order) holding one of their pixels, which is the numbering
/// cv::connectedComponentsWithStats gives, so either can stand for the other. Returns n + 1.
/// Work is proportional to the number of foreground runs plus the image size; buffers passed
/// in are reused.
int connected_components(const cv::Mat& mask, cv::Mat& labels, std::vector<Component>& comps);

/// The same with 4-connectivity; components are numbered in the raster order of their first
/// pixel, as cv::connectedComponentsWithStats(..., 4, CV_32S) numbers them.
int connected_components4(const cv::Mat& mask, cv::Mat& labels, std::vector<Component>& comps);

/// The same for the larger image in which pixel (x, y) of `mask` stands for the block
/// [xs[x], xs[x + 1]) x [ys[y], ys[y + 1]) (xs: mask.cols + 1 ascending edges from 0, ys:
/// mask.rows + 1): `labels` stays at the size of `mask`, while boxes, areas and the numbering
/// are those the larger image's components would have (blocks tile it, so 8-connectivity is
/// the same). Used for masks upsampled by nearest neighbour without upsampling them.
int connected_components_scaled(const cv::Mat& mask, const std::vector<int>& xs,
                                const std::vector<int>& ys, cv::Mat& labels,
                                std::vector<Component>& comps);

}  // namespace uav::stereo
