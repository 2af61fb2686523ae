# Programs built against an installed uavision: find_package + target_link_libraries.
cmake_minimum_required(VERSION 3.25)
project(uav_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(uavision CONFIG REQUIRED)
# The smallest use: a Runtime and one operation.
add_executable(uav_example example.cpp)
target_link_libraries(uav_example PRIVATE uavision::uavision)
# A stereo obstacle detector on a pair (read, or rendered by the example itself).
add_executable(uav_stereo_example stereo_example.cpp)
target_link_libraries(uav_stereo_example PRIVATE uavision::uavision)
