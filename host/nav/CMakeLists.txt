# uavision::nav: the global map (fused height grids, PNG/PLY/OctoMap exports) and the flight
# planner over it. Above io (image writing) and core; it takes grids and poses, not stereo
# results, so it does not need vision.

uav_add_layer(nav BELOW io core SOURCES
  map/global_map.cpp
  map/global_map_integrate.cpp
  map/global_map_explain.cpp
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
target_link_libraries(uavision_nav PRIVATE nlohmann_json::nlohmann_json octomap)
