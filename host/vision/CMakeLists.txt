# uavision::vision: features (MOPS, SIFT, matching), the stereo obstacle pipeline, the
# monocular pipeline, and the writers of their results (result.json, pictures, PFM/PLY sets).
# Above io (calibration, rectification, image formats) and core.

set(UAV_FEATURES_SOURCES
  features/sift.cpp
  features/sift_extrema.cpp
  features/sift_gradients.cpp
  features/sift_orientation.cpp
  features/sift_descriptor.cpp
  features/anms.cpp
  features/mops.cpp
  features/mops_patch.cpp
  features/match_select.cpp
)
# Lets GCC vectorise sqrt and the selects of SIFT's pixel loops (no change to the results).
set_source_files_properties(features/sift_gradients.cpp features/sift_descriptor.cpp
  features/sift_orientation.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
set(UAV_STEREO_SOURCES
  stereo/ground_plane.cpp
  stereo/band_obstacles.cpp
  stereo/edge_surfaces.cpp
  stereo/components.cpp
  stereo/feasible_region.cpp
  stereo/distance_transform.cpp
  stereo/height_grid.cpp
  stereo/stereo_detector.cpp
  stereo/stereo_eval.cpp
  stereo/stereo_fan.cpp
  stereo/sift_stereo.cpp
  stereo/speckles.cpp
  stereo/flying_pixels.cpp
  stereo/edge_snap.cpp
  stereo/mixed_pixels.cpp
  stereo/surface_planes.cpp
  stereo/disparity_noise.cpp
  stereo/hybrid_fill.cpp
  stereo/flat_runs.cpp
  stereo/stereo_result_json.cpp
  stereo/stereo_pictures.cpp
  stereo/stereo_outputs.cpp
)
set(UAV_MONO_SOURCES
  mono/triangulation.cpp
  mono/epipolar_refine.cpp
  mono/merge.cpp
  mono/near_rows.cpp
  mono/point_clusters.cpp
  mono/silhouettes.cpp
  mono/sweep_projection.cpp
  mono/ground_points.cpp
  mono/mono_detector.cpp
  mono/mono_outputs.cpp
)

uav_add_layer(vision BELOW io core
  SOURCES ${UAV_FEATURES_SOURCES} ${UAV_STEREO_SOURCES} ${UAV_MONO_SOURCES})
target_link_libraries(uavision_vision PRIVATE nlohmann_json::nlohmann_json)
