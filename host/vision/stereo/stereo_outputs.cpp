// write_stereo_outputs: every file of one stereo frame, each written atomically.
#include <filesystem>

#include "uav/formats.hpp"
#include "uav/image_io.hpp"
#include "uav/stereo_output.hpp"

namespace uav {

void write_stereo_outputs(const std::string& dir, const StereoResult& r, const StereoParams& p) {
  const std::string d = dir + "/";
  if (!r.rectified_left.empty()) write_image(d + "rectified_left.png", r.rectified_left);
  if (!r.rectified_right.empty()) write_image(d + "rectified_right.png", r.rectified_right);
  if (!r.disparity16.empty()) {
    cv::Mat px;
    r.disparity16.convertTo(px, CV_32F, 1.0 / 16.0);
    px.setTo(0, r.disparity16 <= 0);
    write_pfm(d + "disparity.pfm", px);
    write_disparity16_png(d + "disparity16.png", r.disparity16);
    write_image(d + "disparity_color.png", colorize_disparity(px));
  }
  write_pfm(d + "depth.pfm", r.depth);
  write_ply(d + "points.ply", r.points, r.point_colors);
  write_image(d + "overlay.png", stereo_overlay(r));
  write_image(d + "grid.png", grid_picture(r.grid));
  write_file(d + "result.json", stereo_result_json(r, p) + "\n");
}

}  // namespace uav
