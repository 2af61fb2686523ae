# uavision::nav: the global map (fused height grids, PNG/PLY/OctoMap exports) and the flight
# planner over it. Above io (image writing) and core; it takes grids and poses, not stereo
# results, so it does not need vision.

add_library(uav_nav_internal INTERFACE)
target_include_directories(uav_nav_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uav_nav_internal INTERFACE uav_io_internal)

add_library(uavision_nav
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
target_include_directories(uavision_nav PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uavision_nav PRIVATE $<BUILD_INTERFACE:uav_nav_internal>
  nlohmann_json::nlohmann_json octomap)
target_link_libraries(uavision_nav PUBLIC uavision_io uavision_core)
set_target_properties(uavision_nav PROPERTIES EXPORT_NAME nav)
add_library(uavision::nav ALIAS uavision_nav)
