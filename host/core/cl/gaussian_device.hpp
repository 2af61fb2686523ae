// Gaussian blur on device buffers, for launchers that keep a chain of images on the device
// (gaussian_blur itself, the pyramids, Harris).
#pragma once
#include <string>
#include <vector>

#include "cl/launch.hpp"
#include "uav/border.hpp"

namespace uav::cl_detail {

/// Build options of every program that includes kernels/gaussian.cl ("-DVEC=<n>").
std::string gaussian_options(const Launch& l);

/// The centre-out half kernel wt[0..r] as a read-only device buffer (copied at creation).
cl::Buffer gaussian_weights(Launch& l, const std::vector<float>& half);

/// `planes` stacked dense width x height planes of `src` blurred into `dst` (same layout):
/// rows stage into `tmp`, then cols stage, border `b`. `half` is the centre-out half kernel
/// whose device copy is `wt`.
void gaussian_blur_device(Launch& l, const cl::Buffer& src, const cl::Buffer& tmp,
                          const cl::Buffer& dst, int width, int height, int planes,
                          const cl::Buffer& wt, int r, Border b);

/// Enqueues `k` over `global` (2-D or 3-D) with the work-group shape of the image kernels:
/// 8 x 1 (x 1) on CPU devices, the driver's choice elsewhere. PoCL compiles a work-group
/// function per distinct local size (about a second each); left to itself it picks one per
/// image size, so a fixed shape means one compile per kernel, at the same speed. Kernels
/// return early for work-items past the image.
void run_image_kernel(Launch& l, cl::Kernel& k, const cl::NDRange& global);

/// uav::Border as the kernels' int code (0 replicate, 1 reflect-101).
inline int border_code(Border b) {
  return b == Border::Reflect101 ? 1 : 0;
}

}  // namespace uav::cl_detail
