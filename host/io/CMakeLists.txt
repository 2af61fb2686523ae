# uavision::io: images (8/16-bit reading, colour pictures), PFM/PLY/disparity files,
# calibration files and rectification maps, trajectories (poses), and MAVLink (messages,
# transports, the OBSTACLE_DISTANCE fan from a depth map). Above core only.

uav_add_layer(io BELOW core SOURCES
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
target_link_libraries(uavision_io PUBLIC opencv_imgcodecs opencv_calib3d)
