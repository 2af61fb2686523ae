find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by the tests and the benchmarks (bench/ links it too).
add_library(uav_test_support STATIC support/test_support.cpp)
target_sources(uav_test_support PRIVATE support/synthetic_depth.cpp)
target_sources(uav_test_support PRIVATE support/synthetic_course.cpp)
target_sources(uav_test_support PRIVATE support/opencv_mono_reference.cpp)
target_include_directories(uav_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uav_test_support PUBLIC uavision_vision opencv_features2d opencv_calib3d)
target_compile_definitions(uav_test_support PRIVATE UAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Core tests: runtime, kernels, ops (no file I/O, so they can be carried to a GPU machine).
add_executable(uav_core_tests
  test_runtime.cpp
  test_parallel.cpp
  test_device_faults.cpp
  test_box_filter.cpp
  test_match_descriptors.cpp
  test_match_select.cpp
  test_gaussian.cpp
  test_harris.cpp
  test_pyramid.cpp
  test_threshold.cpp
  test_morphology.cpp
  test_disparity_to_depth.cpp
  test_band_mask.cpp
  test_sad_disparity.cpp
  test_sgm_disparity.cpp
  test_remap.cpp
  test_sift.cpp
  test_mops.cpp
)
target_link_libraries(uav_core_tests PRIVATE uav_core_internal)
# Keeps the binary's shared libraries to those it uses (no image codecs: it is carried to GPU
# machines), although the features' tests link the vision layer.
target_link_options(uav_core_tests PRIVATE LINKER:--as-needed)
target_link_libraries(uav_core_tests PRIVATE uav_test_support GTest::gtest_main)
target_link_libraries(uav_core_tests PRIVATE opencv_features2d)  # cv::BFMatcher reference
target_compile_definitions(uav_core_tests PRIVATE UAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Everything above the core: file formats, pipelines, the CLI.
add_executable(uav_tests
  support/cli_runner.cpp
  support/stereo_scoring.cpp
  test_stereo_pipeline.cpp
  test_near_range.cpp
  test_kitti.cpp
  test_stereo_matchers.cpp
  test_sgm_segment_fill.cpp
  test_cli_info.cpp
  test_cli_stereo.cpp
  test_cli_trace.cpp
  test_contracts.cpp
  test_data_required.cpp
  support/ray_cast_depth.cpp
  test_sift_quality.cpp
  test_mops_orientation.cpp
  test_obstacle_distance.cpp
  test_obstacle_distance_scenes.cpp
  test_mavlink.cpp
  test_mavlink_options.cpp
  test_mavlink_receive.cpp
  test_cli_fly.cpp
  test_sgm_near_end.cpp
  test_sgm_low_texture_near.cpp
  test_ground_tilt.cpp
  ${PROJECT_SOURCE_DIR}/apps/uavision/fly_course.cpp
  ${PROJECT_SOURCE_DIR}/apps/uavision/fan_orientation.cpp
  ${PROJECT_SOURCE_DIR}/apps/uavision/mavlink_options.cpp
  ${PROJECT_SOURCE_DIR}/apps/uavision/frame_source.cpp
  test_calibration_io.cpp
  test_rectification.cpp
  support/row_alignment.cpp
  test_equidistant_pair.cpp
  test_formats.cpp
  test_poses.cpp
  test_synth.cpp
  test_synth_variations.cpp
  test_cli_synth.cpp
  test_middlebury.cpp
  test_global_map.cpp
  test_global_map_exports.cpp
  test_global_map_sensor.cpp
  test_map_evidence.cpp
  test_planner.cpp
  test_planner_course.cpp
  test_next_waypoint.cpp
  test_mono_pipeline.cpp
  test_mono_silhouettes.cpp
  test_mono_merge.cpp
  test_mono_point_clusters.cpp
  test_mono_sweep_helpers.cpp
  test_epipolar_refine.cpp
  test_cli_sequence.cpp
  test_cli_sequence_sources.cpp
  support/course_flight.cpp
  test_course_flights.cpp
)
target_include_directories(uav_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/uavision)
target_link_libraries(uav_tests PRIVATE CLI11::CLI11)
target_link_libraries(uav_tests PRIVATE uav_vision_internal uav_nav_internal uav_sim_internal)
target_link_libraries(uav_tests PRIVATE uav_test_support uavision GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_link_libraries(uav_tests PRIVATE octomap)
target_compile_definitions(uav_tests PRIVATE
  UAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  UAV_CLI_PATH="$<TARGET_FILE:uavision_cli>"
  UAV_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(uav_tests uavision_cli)
target_link_libraries(uav_tests PRIVATE opencv_features2d)  # cv::SIFT reference
target_link_libraries(uav_tests PRIVATE opencv_videoio)  # cv::VideoWriter for sequence --video

gtest_discover_tests(uav_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(uav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The installed package: install this build into a scratch prefix, then configure, build and
# run examples/ against it with find_package(uavision CONFIG REQUIRED).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME InstalledPackage.ExampleBuildsAndRuns
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -DLIB_DIR=${CMAKE_INSTALL_LIBDIR} -DPYTHON=${Python3_EXECUTABLE} -DNM=${CMAKE_NM}
          -DOBJDUMP=${CMAKE_OBJDUMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_example.cmake)
set_tests_properties(InstalledPackage.ExampleBuildsAndRuns PROPERTIES TIMEOUT 600)

# MAVLink interoperability: frames written by uavision, decoded and checked by node-mavlink.
add_executable(uav_mavlink_interop_writer mavlink_interop/write_frames.cpp
  support/ray_cast_depth.cpp)
target_include_directories(uav_mavlink_interop_writer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uav_mavlink_interop_writer PRIVATE uavision nlohmann_json::nlohmann_json)
add_test(NAME MavlinkInterop.NodeMavlinkDecodesFrames
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_interop/run_interop.sh
          $<TARGET_FILE:uav_mavlink_interop_writer> ${CMAKE_CURRENT_BINARY_DIR}/mavlink_interop
          ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_interop)
set_tests_properties(MavlinkInterop.NodeMavlinkDecodesFrames PROPERTIES SKIP_RETURN_CODE 77
  TIMEOUT 600)
# The closed loop: a node-mavlink simulated autopilot flies three courses with `uavision fly
# --sim` on each backend (one at a time: they time the loop on shared cores).
foreach(backend OpenCL Fallback)
  string(TOLOWER ${backend} backend_flag)
  foreach(course Wall PostBeforeWall GapBetweenBoxes)
    if(course STREQUAL "Wall")
      set(course_file course_wall.json)
    elseif(course STREQUAL "PostBeforeWall")
      set(course_file course_post.json)
    else()
      set(course_file course_gap.json)
    endif()
    add_test(NAME Sitl${backend}.${course}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sitl/run_sitl.sh $<TARGET_FILE:uavision_cli>
              ${CMAKE_CURRENT_BINARY_DIR}/sitl ${CMAKE_CURRENT_SOURCE_DIR}/sitl ${course_file}
              ${backend_flag})
    set_tests_properties(Sitl${backend}.${course} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
      RESOURCE_LOCK sitl_loop FIXTURES_REQUIRED node_mavlink)
  endforeach()
endforeach()
add_test(NAME Sitl.InstallNodeMavlink
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_interop/install_node_mavlink.sh
          ${CMAKE_CURRENT_BINARY_DIR}/sitl ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_interop)
set_tests_properties(Sitl.InstallNodeMavlink PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  FIXTURES_SETUP node_mavlink)
# StereoBM and initUndistortRectifyMap, the references of sad_disparity and remap.
target_link_libraries(uav_core_tests PRIVATE opencv_calib3d)
target_sources(uav_tests PRIVATE test_components.cpp test_distance_transform.cpp)
target_sources(uav_tests PRIVATE test_band_obstacles.cpp test_disparity_cleanup.cpp)
target_sources(uav_tests PRIVATE test_input_bits.cpp test_input_bits_sources.cpp)
target_sources(uav_tests PRIVATE test_speckles.cpp test_edge_snap.cpp)
target_sources(uav_tests PRIVATE test_hybrid_fill.cpp)
target_sources(uav_tests PRIVATE test_flat_runs.cpp)
target_sources(uav_tests PRIVATE test_ground_plane.cpp test_flying_pixels.cpp)
# The fuzz harnesses replayed over tests/fuzz_regressions and fuzz/seeds (no libFuzzer needed).
target_sources(uav_tests PRIVATE test_fuzz_regressions.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/harness_calibration.cpp ${PROJECT_SOURCE_DIR}/fuzz/harness_poses.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/harness_pfm.cpp ${PROJECT_SOURCE_DIR}/fuzz/harness_stereo.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/harness_mono.cpp ${PROJECT_SOURCE_DIR}/fuzz/harness_mavlink.cpp)
# Determinism run after run, detectors in threads on one shared Runtime.
target_sources(uav_tests PRIVATE test_determinism.cpp)
# Bad input, table-driven, through the CLI and the API.
target_sources(uav_tests PRIVATE test_bad_input.cpp)
# ThreadSanitizer builds need only the threaded tests of uav_tests: a small executable of
# them (scheduler, detectors on a shared Runtime, determinism) instead of all of uav_tests.
if(UAV_SANITIZE MATCHES "thread")
  add_executable(uav_thread_tests support/cli_runner.cpp test_determinism.cpp
    test_mono_pipeline.cpp)
  target_link_libraries(uav_thread_tests PRIVATE uav_vision_internal)
  target_link_libraries(uav_thread_tests PRIVATE uav_test_support uavision GTest::gtest_main
    nlohmann_json::nlohmann_json opencv_features2d opencv_calib3d)
  target_compile_definitions(uav_thread_tests PRIVATE
    UAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UAV_CLI_PATH="$<TARGET_FILE:uavision_cli>"
    UAV_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch_thread")
  add_dependencies(uav_thread_tests uavision_cli)
  gtest_discover_tests(uav_thread_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
# The include graph against the layers (docs/layers.md): seconds, no build needed.
add_test(NAME Layering.IncludeGraph
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py
          ${PROJECT_SOURCE_DIR})
set_tests_properties(Layering.IncludeGraph PROPERTIES TIMEOUT 60)
