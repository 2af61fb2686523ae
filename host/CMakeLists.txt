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
# uav_<layer>_internal (build tree only, never installed) carries a layer's private include
# folder and those of the layers below it: what a higher layer's sources (and the tests) may
# reach of the lower layers' internals.

set(UAV_GEN_DIR ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(vision)
add_subdirectory(nav)
add_subdirectory(sim)

add_library(uavision INTERFACE)
target_link_libraries(uavision INTERFACE uavision_core uavision_io uavision_vision uavision_nav
  uavision_sim)
add_library(uavision::uavision ALIAS uavision)
