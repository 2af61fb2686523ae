# uavision::io: images (8/16-bit reading, colour pictures), PFM/PLY/disparity files,
# calibration files and rectification maps, trajectories (poses), and MAVLink (messages,
# transports, the OBSTACLE_DISTANCE fan from a depth map). Above core only.

add_library(uav_io_internal INTERFACE)
target_include_directories(uav_io_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uav_io_internal INTERFACE uav_core_internal)

add_library(uavision_io
  formats/image_io.cpp
  formats/pfm.cpp
  formats/ply.cpp
  formats/disparity_image.cpp
  formats/disparity_file_eval.cpp
  calibration/field_reader.cpp
  calibration/calibration_fields.cpp
  calibration/calibration_read.cpp
  calibration/calibration_write.cpp
  calibration/rectification.cpp
  calibration/poses.cpp
  mavlink/obstacle_sectors.cpp
  mavlink/obstacle_distance.cpp
  mavlink/mavlink_messages.cpp
  mavlink/mavlink_link.cpp
  mavlink/mavlink_file_sink.cpp
  mavlink/mavlink_udp_sink.cpp
  mavlink/mavlink_output.cpp
  mavlink/mavlink_parser.cpp
  mavlink/mavlink_decode.cpp
  mavlink/mavlink_udpin.cpp
  mavlink/mavlink_serial.cpp
  mavlink/mavlink_transport.cpp
  mavlink/mavlink_connection.cpp
  mavlink/mavlink_pose.cpp
)
target_include_directories(uavision_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uavision_io PRIVATE $<BUILD_INTERFACE:uav_io_internal>)
target_link_libraries(uavision_io PUBLIC uavision_core opencv_imgcodecs opencv_calib3d)
set_target_properties(uavision_io PROPERTIES EXPORT_NAME io)
add_library(uavision::io ALIAS uavision_io)
