# uavision::sim: random and scripted scenes, the ray tracer that renders them into stereo and
# mono pairs and flight sequences, and their ground truth. Above io (calibration, poses) and
# core.

add_library(uav_sim_internal INTERFACE)
target_include_directories(uav_sim_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uav_sim_internal INTERFACE uav_io_internal)

add_library(uavision_sim
  synth/texture.cpp
  synth/tracer.cpp
  synth/render.cpp
  synth/obstacle_truth.cpp
  synth/random_scene.cpp
  synth/mono_pair.cpp
  synth/flight_sequence.cpp
)
target_include_directories(uavision_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uavision_sim PRIVATE $<BUILD_INTERFACE:uav_sim_internal>)
target_link_libraries(uavision_sim PUBLIC uavision_io uavision_core)
set_target_properties(uavision_sim PROPERTIES EXPORT_NAME sim)
add_library(uavision::sim ALIAS uavision_sim)
