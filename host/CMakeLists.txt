# uavision_core: runtime, kernels, fallback, ops, features (OpenCV core/imgproc, Eigen, OpenCL).
# uavision: file formats, pipelines' I/O (adds imgcodecs, calib3d, nlohmann-json).

set(UAV_GEN_DIR ${PROJECT_BINARY_DIR}/generated)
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
  ${PROJECT_SOURCE_DIR}/fallback/sgm_disparity.cpp
  ${PROJECT_SOURCE_DIR}/fallback/remap.cpp
  ${PROJECT_SOURCE_DIR}/fallback/parallel.cpp
)
# No a*b+c -> FMA contraction in the CPU twins (GCC contracts by default in C++, and does use
# FMA in the AVX-512 clones of fallback/simd_clones.hpp): they must match the kernels' floats.
set(UAV_OPS_SOURCES
  ops/validate.cpp
  ops/box_filter.cpp
  ops/match_descriptors.cpp
  features/match_select.cpp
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
  stereo/stereo_eval.cpp
)
set(UAV_FEATURES_SOURCES
  features/sift.cpp
  features/sift_extrema.cpp
  features/sift_gradients.cpp
  features/sift_orientation.cpp
  features/sift_descriptor.cpp
  features/anms.cpp
  features/mops.cpp
  features/mops_patch.cpp
)
# Lets GCC vectorise sqrt and the selects of SIFT's pixel loops (no change to the results).
set_source_files_properties(features/sift_gradients.cpp features/sift_descriptor.cpp
  features/sift_orientation.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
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

add_library(uavision_core
  runtime.cpp
  version.cpp
  ${UAV_OPS_SOURCES}
  ${UAV_FALLBACK_SOURCES}
  ${UAV_FEATURES_SOURCES}
)
target_include_directories(uavision_core
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR} ${UAV_GEN_DIR})
target_link_libraries(uavision_core PUBLIC opencv_core opencv_imgproc Eigen3::Eigen Threads::Threads)
target_compile_definitions(uavision_core PRIVATE UAV_VERSION="${PROJECT_VERSION}")
if(UAV_WITH_OPENCL)
  uav_embed_kernels(UAV_KERNEL_CPP ${UAV_GEN_DIR} ${UAV_KERNEL_FILES})
  target_sources(uavision_core PRIVATE ${UAV_CL_SOURCES} ${UAV_KERNEL_CPP})
  target_compile_definitions(uavision_core PRIVATE UAV_HAVE_OPENCL=1)
  target_link_libraries(uavision_core PRIVATE OpenCL::OpenCL)
endif()
set_target_properties(uavision_core PROPERTIES EXPORT_NAME core)
add_library(uavision::core ALIAS uavision_core)

set(UAV_MAP_SOURCES
  map/global_map.cpp
  map/global_map_integrate.cpp
  map/global_map_png.cpp
  map/global_map_ply.cpp
  map/global_map_octomap.cpp
  map/box_clearance.cpp
  map/plan_grid.cpp
  map/planner.cpp
  map/goal_tolerance.cpp
  map/ground_height.cpp
  map/path_json.cpp
  map/next_waypoint.cpp
)

add_library(uavision
  io/image_io.cpp
  io/stereo_result_json.cpp
  io/stereo_pictures.cpp
  io/stereo_outputs.cpp
  stereo/ground_plane.cpp
  stereo/band_obstacles.cpp
  stereo/feasible_region.cpp
  stereo/height_grid.cpp
  stereo/stereo_detector.cpp
  stereo/sift_stereo.cpp
  stereo/speckles.cpp
  stereo/mixed_pixels.cpp
  stereo/surface_planes.cpp
  stereo/hybrid_fill.cpp
  stereo/flat_runs.cpp
  scheduler.cpp
  mono/triangulation.cpp
  mono/epipolar_refine.cpp
  mono/merge.cpp
  mono/silhouettes.cpp
  mono/ground_points.cpp
  mono/mono_detector.cpp
  io/mono_outputs.cpp
  mavlink/obstacle_sectors.cpp
  mavlink/obstacle_distance.cpp
  mavlink/mavlink_messages.cpp
  mavlink/mavlink_link.cpp
  mavlink/mavlink_file_sink.cpp
  mavlink/mavlink_udp_sink.cpp
  mavlink/mavlink_output.cpp
  mavlink/mavlink_parser.cpp
  mavlink/mavlink_decode.cpp
  mavlink/mavlink_udpin.cpp
  mavlink/mavlink_serial.cpp
  mavlink/mavlink_transport.cpp
  mavlink/mavlink_connection.cpp
  mavlink/mavlink_pose.cpp
  io/field_reader.cpp
  io/calibration_fields.cpp
  io/calibration_read.cpp
  io/calibration_write.cpp
  io/rectification.cpp
  io/pfm.cpp
  io/ply.cpp
  io/disparity_image.cpp
  io/disparity_file_eval.cpp
  io/poses.cpp
  synth/texture.cpp
  synth/tracer.cpp
  synth/render.cpp
  synth/obstacle_truth.cpp
  synth/random_scene.cpp
  synth/mono_pair.cpp
  synth/flight_sequence.cpp
  ${UAV_MAP_SOURCES}
)
target_include_directories(uavision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(uavision PUBLIC uavision_core opencv_imgcodecs opencv_calib3d
  PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(uavision PRIVATE octomap)
add_library(uavision::uavision ALIAS uavision)
target_sources(uavision PRIVATE stereo/components.cpp)
