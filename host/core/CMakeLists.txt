# uavision::core: Runtime, the public image operations (ops/), their OpenCL launchers (cl/),
# the kernels (kernels/), their CPU twins (fallback/) and util/ (thread pool, parallel tasks,
# concurrent branches). Links only OpenCV core/imgproc, Eigen, Threads and OpenCL: no file I/O.

set(UAV_FALLBACK_SOURCES
  ${PROJECT_SOURCE_DIR}/fallback/box_filter.cpp
  ${PROJECT_SOURCE_DIR}/fallback/match_descriptors.cpp
  ${PROJECT_SOURCE_DIR}/fallback/parallel_rows.cpp
  ${PROJECT_SOURCE_DIR}/fallback/gaussian.cpp
  ${PROJECT_SOURCE_DIR}/fallback/harris.cpp
  ${PROJECT_SOURCE_DIR}/fallback/pyramid.cpp
  ${PROJECT_SOURCE_DIR}/fallback/threshold.cpp
  ${PROJECT_SOURCE_DIR}/fallback/morphology.cpp
  ${PROJECT_SOURCE_DIR}/fallback/disparity_to_depth.cpp
  ${PROJECT_SOURCE_DIR}/fallback/band_mask.cpp
  ${PROJECT_SOURCE_DIR}/fallback/sad_disparity.cpp
  ${PROJECT_SOURCE_DIR}/fallback/sgm_aggregate.cpp
  ${PROJECT_SOURCE_DIR}/fallback/sgm_disparity.cpp
  ${PROJECT_SOURCE_DIR}/fallback/sgm_select.cpp
  ${PROJECT_SOURCE_DIR}/fallback/remap.cpp
)
# No a*b+c -> FMA contraction in the CPU twins (the top-level -ffp-contract=off; GCC contracts
# by default in C++, and does use FMA in the AVX-512 clones of fallback/simd_clones.hpp): they
# must match the kernels' floats.
set(UAV_OPS_SOURCES
  ops/validate.cpp
  ops/box_filter.cpp
  ops/match_descriptors.cpp
  ops/gaussian.cpp
  ops/harris.cpp
  ops/pyramid.cpp
  ops/threshold.cpp
  ops/morphology.cpp
  ops/disparity_to_depth.cpp
  ops/band_mask.cpp
  ops/sad_disparity.cpp
  ops/sgm_disparity.cpp
  ops/remap.cpp
)
set(UAV_UTIL_SOURCES
  util/parallel.cpp
  util/trace.cpp
  util/scheduler.cpp
)
set(UAV_CL_SOURCES
  cl/cl_errors.cpp
  cl/device_context.cpp
  cl/launch.cpp
  cl/box_filter_cl.cpp
  cl/match_descriptors_cl.cpp
  cl/gaussian_cl.cpp
  cl/harris_cl.cpp
  cl/pyramid_cl.cpp
  cl/buffer_pool.cpp
  cl/threshold_cl.cpp
  cl/morphology_cl.cpp
  cl/disparity_to_depth_cl.cpp
  cl/band_mask_cl.cpp
  cl/padded_image.cpp
  cl/sad_disparity_cl.cpp
  cl/sgm_disparity_cl.cpp
  cl/remap_cl.cpp
)

# uav_core_internal also holds the project root (fallback/ headers are included as
# "fallback/x.hpp") and the generated kernel sources.
uav_add_layer(core SOURCES
  runtime.cpp
  version.cpp
  ${UAV_OPS_SOURCES}
  ${UAV_UTIL_SOURCES}
  ${UAV_FALLBACK_SOURCES}
)
target_include_directories(uav_core_internal INTERFACE ${PROJECT_SOURCE_DIR} ${UAV_GEN_DIR})
target_link_libraries(uavision_core PUBLIC opencv_core opencv_imgproc Eigen3::Eigen Threads::Threads)
target_compile_definitions(uavision_core PRIVATE UAV_VERSION="${PROJECT_VERSION}")
if(UAV_WITH_OPENCL)
  uav_embed_kernels(UAV_KERNEL_CPP ${UAV_GEN_DIR} ${UAV_KERNEL_FILES})
  target_sources(uavision_core PRIVATE ${UAV_CL_SOURCES} ${UAV_KERNEL_CPP})
  # On the private include folders: runtime_impl.hpp and ops/dispatch.hpp read it, so every
  # file that can include them (the layers above, the tests) sees the same Runtime::Impl.
  target_compile_definitions(uav_core_internal INTERFACE UAV_HAVE_OPENCL=1)
  target_link_libraries(uav_core_internal INTERFACE OpenCL::OpenCL)
  target_link_libraries(uavision_core PRIVATE OpenCL::OpenCL)
endif()
