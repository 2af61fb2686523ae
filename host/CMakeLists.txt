# The library's layers, lowest first. Each is a folder with its own target and its own public
# headers (<layer>/include/uav/, merged into one include/uav/ by the install); docs/layers.md
# says why the order is what it is. A layer's include path holds only its own and lower layers'
# folders, so a wrong-way include does not compile; the LayeringCheck ctest reads the include
# graph of every file as well.
#
#   core    uavision::core    runtime, ops, OpenCL launchers, kernels/, fallback/, util/
#   io      uavision::io      image/PFM/PLY formats, calibration, rectification, poses, MAVLink
#   vision  uavision::vision  features, stereo, mono, and the writers of their results
#   nav     uavision::nav     global map, planner
#   sim     uavision::sim     synthetic scenes and their renderer
#   uavision::uavision        all of the above: what users link
#
set(UAV_GEN_DIR ${PROJECT_BINARY_DIR}/generated)

# uav_add_layer(<layer> BELOW <lower layers...> SOURCES <files...>): the static library
# uavision_<layer> (exported as uavision::<layer>) of the folder host/<layer>, with its public
# headers in host/<layer>/include/, and uav_<layer>_internal (build tree only, never installed):
# the layer's private include folder and those of the layers below it, what a higher layer's
# sources (and the tests) may reach of the lower layers' internals. The layer links the
# layers below it publicly and their internals privately.
function(uav_add_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "BELOW;SOURCES")
  set(internal uav_${layer}_internal)
  add_library(${internal} INTERFACE)
  target_include_directories(${internal} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  set(target uavision_${layer})
  add_library(${target} ${arg_SOURCES})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${internal}>)
  foreach(lower IN LISTS arg_BELOW)
    target_link_libraries(${internal} INTERFACE uav_${lower}_internal)
    target_link_libraries(${target} PUBLIC uavision_${lower})
  endforeach()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  add_library(uavision::${layer} ALIAS ${target})
endfunction()


add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(vision)
add_subdirectory(nav)
add_subdirectory(sim)

add_library(uavision INTERFACE)
target_link_libraries(uavision INTERFACE uavision_core uavision_io uavision_vision uavision_nav
  uavision_sim)
add_library(uavision::uavision ALIAS uavision)
