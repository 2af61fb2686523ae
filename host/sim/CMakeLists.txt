# uavision::sim: random and scripted scenes, the ray tracer that renders them into stereo and
# mono pairs and flight sequences, and their ground truth. Above io (calibration, poses) and
# core.

uav_add_layer(sim BELOW io core SOURCES
  synth/texture.cpp
  synth/tracer.cpp
  synth/render.cpp
  synth/obstacle_truth.cpp
  synth/random_scene.cpp
  synth/mono_pair.cpp
  synth/flight_sequence.cpp
)
