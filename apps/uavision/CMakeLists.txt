add_executable(uavision_cli
  main.cpp
  cmd_info.cpp
  cmd_box_filter.cpp
  cmd_stereo.cpp
  cmd_mono.cpp
  arg_parsing.cpp
  frame_stats.cpp
  mavlink_options.cpp
  cmd_synth.cpp
  cmd_eval_stereo.cpp
  cmd_sequence.cpp
  stereo_shared.cpp
  frame_source.cpp
  realtime_feed.cpp
  sequence_inputs.cpp
  sequence_stereo.cpp
  sequence_mono.cpp
  cmd_fly.cpp
  fly_loop.cpp
  fly_course.cpp
  fan_orientation.cpp
  fly_sources.cpp
  map_outputs.cpp
  map_flags.cpp
)
set_target_properties(uavision_cli PROPERTIES OUTPUT_NAME uavision)
target_link_libraries(uavision_cli PRIVATE uavision CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(uavision_cli PRIVATE opencv_videoio)  # --video, --camera-index
