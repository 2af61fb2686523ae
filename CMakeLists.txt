cmake_minimum_required(VERSION 3.25)
project(uavision VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Camera-only obstacle detection and avoidance for small UAVs")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAV_WITH_OPENCL "Build the OpenCL backend" ON)
option(UAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UAV_BUILD_BENCH "Build the Google Benchmark binary uav_bench" ON)
option(UAV_WERROR "Treat warnings as errors" OFF)
option(UAV_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang++ only; see scripts/fuzz.sh)" OFF)
set(UAV_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

add_compile_options(-Wall -Wextra)
# Never fuse a*b+c into an FMA (even with -march=native): the CPU fallback must round exactly
# as the kernels do (they say #pragma OPENCL FP_CONTRACT OFF).
add_compile_options(-ffp-contract=off)
if(UAV_WERROR)
  add_compile_options(-Werror)
endif()
if(UAV_SANITIZE)
  add_compile_options(-fsanitize=${UAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${UAV_SANITIZE})
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)  # GlobalMap's .bt export (Debian liboctomap-dev)
if(UAV_WITH_OPENCL)
  find_package(OpenCL REQUIRED)
endif()

include(EmbedKernels)
# Every kernel file, listed explicitly (no glob): adding a .cl means adding it here.
set(UAV_KERNEL_FILES
  kernels/common.cl
  kernels/box_filter.cl
  kernels/match_descriptors.cl
  kernels/gaussian.cl
  kernels/harris.cl
  kernels/pyramid.cl
  kernels/threshold.cl
  kernels/morphology.cl
  kernels/disparity_to_depth.cl
  kernels/band_mask.cl
  kernels/vector_access.cl
  kernels/sad_disparity.cl
  kernels/sgm_disparity.cl
  kernels/remap.cl
)

add_subdirectory(host)
add_subdirectory(apps/uavision)

if(UAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(UAV_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UAV_BUILD_FUZZ needs CMAKE_CXX_COMPILER=clang++ (libFuzzer)")
  endif()
  add_subdirectory(fuzz)
endif()

# Install: headers, libraries, CLI and a CMake package config for find_package(uavision).
include(CMakePackageConfigHelpers)
# Each layer's host/<layer>/include/uav/ merges into one include/uav/.
foreach(layer core io vision nav sim)
  install(DIRECTORY host/${layer}/include/uav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
# The JSON Schemas of the CLI's outputs (contracts/, kept identical to ../shared/contracts).
install(DIRECTORY contracts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/uavision/contracts)
install(TARGETS uavision_core uavision_io uavision_vision uavision_nav uavision_sim uavision
  EXPORT uavisionTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS uavision_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT uavisionTargets NAMESPACE uavision:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavision)
configure_package_config_file(cmake/uavisionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uavisionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavision)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uavisionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uavisionConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uavisionConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavision)
