// Padded device images: rectangular transfers between cv::Mat rows and margin-padded rows.
#include "cl/padded_image.hpp"

namespace uav::cl_detail {

PaddedLayout::PaddedLayout(int cols_, int rows_, int margin_, int vec)
    : cols(cols_), rows(rows_), margin(margin_), pitch(2 * margin_ + int(round_up(cols_, vec))) {}

std::string vector_access_options(const Launch& l) {
  return "-DVEC=" + std::to_string(l.vector_width()) +
         " -DUNALIGNED_VECTORS=" + (l.device_type() == "CPU" ? "1" : "0");
}

cl::Buffer upload_padded(Launch& l, const cv::Mat& m, const PaddedLayout& layout) {
  const std::size_t e = m.elemSize();
  cl::Buffer buf = l.alloc(layout.plane_elems() * e);
  cl::array<cl::size_type, 3> buf_origin{layout.margin * e, 0, 0}, host_origin{0, 0, 0};
  cl::array<cl::size_type, 3> region{m.cols * e, static_cast<cl::size_type>(m.rows), 1};
  l.queue().enqueueWriteBufferRect(buf, CL_FALSE, buf_origin, host_origin, region, layout.pitch * e,
                                   0, m.step[0], 0, m.data);
  return buf;
}

void download_padded(Launch& l, const cl::Buffer& buf, const PaddedLayout& layout,
                     std::size_t plane, cv::Mat& dst) {
  const std::size_t e = dst.elemSize();
  cl::array<cl::size_type, 3> buf_origin{layout.margin * e, plane * layout.rows, 0};
  cl::array<cl::size_type, 3> host_origin{0, 0, 0};
  cl::array<cl::size_type, 3> region{dst.cols * e, static_cast<cl::size_type>(dst.rows), 1};
  l.queue().enqueueReadBufferRect(buf, CL_TRUE, buf_origin, host_origin, region, layout.pitch * e,
                                  0, dst.step[0], 0, dst.data);
}

}  // namespace uav::cl_detail
