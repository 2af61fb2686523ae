find_package(benchmark REQUIRED)
add_executable(uav_bench
  bench_support.cpp
  bench_box_filter.cpp
  bench_match_descriptors.cpp
  bench_opencv_ocl.cpp
  bench_gaussian.cpp
  bench_harris.cpp
  bench_pyramid.cpp
  bench_threshold.cpp
  bench_morphology.cpp
  bench_disparity_to_depth.cpp
  bench_band_mask.cpp
  bench_sad_disparity.cpp
  bench_sgm_disparity.cpp
  bench_remap.cpp
  bench_sift.cpp
  bench_mops.cpp
  bench_map.cpp
  bench_stereo_pipeline.cpp
  bench_mono_pipeline.cpp
  mono_scenes.cpp
  scene_sets.cpp
)
target_link_libraries(uav_bench PRIVATE uav_test_support benchmark::benchmark_main opencv_imgproc)
target_link_libraries(uav_bench PRIVATE opencv_features2d)  # cv::BFMatcher reference
target_link_libraries(uav_bench PRIVATE opencv_calib3d)
target_link_libraries(uav_bench PRIVATE uavision)

# Middlebury 2001/2003 accuracy and timing of sad_disparity against cv::StereoBM.
add_executable(uav_eval_middlebury eval_middlebury.cpp)
target_link_libraries(uav_eval_middlebury PRIVATE uav_test_support uavision opencv_calib3d)

# SAD / SIFT / hybrid stereo matchers: Middlebury, rendered scenes, time per frame.
add_executable(uav_eval_matchers eval_matchers.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/stereo_scoring.cpp)
target_link_libraries(uav_eval_matchers PRIVATE uav_test_support uavision opencv_calib3d)

# sgm_disparity against cv::StereoSGBM: Middlebury 2001/2003 and rendered scenes.
add_executable(uav_eval_sgm eval_sgm.cpp sgm_keys.cpp)
target_link_libraries(uav_eval_sgm PRIVATE uav_test_support uavision opencv_calib3d)

# Rendered scene sets: matchers, ground-truth disparity and the depth oracle, one scoring.
add_executable(uav_eval_scenes eval_scenes.cpp depth_oracle.cpp edge_mix.cpp merge_gaps.cpp scene_diagnosis.cpp
  scene_sets.cpp sgm_keys.cpp ${PROJECT_SOURCE_DIR}/tests/support/stereo_scoring.cpp)
target_link_libraries(uav_eval_scenes PRIVATE uav_test_support uavision)

# Closed-loop flights through rendered gap courses: 320x240 / 640x480, PNG / JPEG q70-90.
add_executable(uav_eval_courses eval_courses.cpp map_variant.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/course_flight.cpp)
target_link_libraries(uav_eval_courses PRIVATE uav_test_support uavision)

# The monocular pipeline on rendered pairs of unseen scenes: recall, shape classes, depth, time.
add_executable(uav_eval_mono eval_mono.cpp mono_scenes.cpp scene_sets.cpp)
target_link_libraries(uav_eval_mono PRIVATE uav_test_support uavision)

# The monocular pipeline and the OpenCV SIFT pipeline on KITTI and EuRoC frames with poses
# against the stereo depth of the same scene.
add_executable(uav_eval_mono_real eval_mono_real.cpp)
target_link_libraries(uav_eval_mono_real PRIVATE uav_test_support uavision)

# One rendered flight mapped from lossless and from JPEG frames: occupied cells by distance to
# the true obstacles.
add_executable(uav_eval_map_codecs eval_map_codecs.cpp map_variant.cpp)
target_link_libraries(uav_eval_map_codecs PRIVATE uav_test_support uavision opencv_videoio)
