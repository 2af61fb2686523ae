#!/usr/bin/env bash
# Sets everything up, builds, and runs uavision on built-in data (scenes it renders itself):
# the stereo obstacle pipeline, the monocular MOPS + SIFT pipeline, and a rendered flight
# through an obstacle course mapped and planned over by `uavision sequence`. Results:
# ./demo-out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
out=demo-out
rm -rf "$out"
mkdir -p "$out"
uav=build/apps/uavision/uavision
echo "== uavision info"
"$uav" info
echo "== render a stereo scene (boxes, poles, an open frame) with ground truth"
"$uav" synth --seed 105 --out "$out/scene"
echo "== stereo obstacles (DJI Guidance method), MAVLink OBSTACLE_DISTANCE frames to a file"
"$uav" stereo --calib "$out/scene/calib.yaml" --left "$out/scene/left.png" \
  --right "$out/scene/right.png" --out "$out/stereo" --mavlink-file "$out/stereo/obstacle_distance.mavlink"
"$uav" eval-stereo --disparity "$out/stereo/disparity.pfm" --gt "$out/scene/gt_disparity.pfm"
echo "== render a moving-camera pair and run the monocular pipeline (Lee et al.)"
"$uav" synth --mono --seed 3 --out "$out/mono_scene"
"$uav" mono --calib "$out/mono_scene/intrinsics.yaml" \
  --frames "$out/mono_scene/prev.png" "$out/mono_scene/cur.png" \
  --poses "$out/mono_scene/poses.txt" --out "$out/mono"
echo "== render a 4 s flight through an obstacle course (80 stereo frames with poses)"
"$uav" synth --sequence 80 --seed 13 --out "$out/flight"
echo "== map the flight and plan to a goal 4 m past its end, every frame (uavision sequence)"
"$uav" sequence --calib "$out/flight/calib.yaml" --left-dir "$out/flight/left" \
  --right-dir "$out/flight/right" --poses "$out/flight/poses.txt" --poses-frame camera \
  --up 0,-1,0 --goal 0.3,0,10 --out "$out/sequence"
echo
echo "demo results are in $(pwd)/$out:"
echo "  stereo/overlay.png      obstacles per distance band, feasible regions, steering"
echo "  stereo/result.json      machine-readable result (contracts/stereo-result.schema.json)"
echo "  stereo/disparity_color.png, grid.png, points.ply, depth.pfm"
echo "  mono/overlay.png        outlines (MOPS) with interior points (SIFT) and shape class"
echo "  mono/result.json, points.csv, matches.png"
echo "  sequence/map.png        top-down global map with the vehicle track (blue) and the"
echo "                          planned path (green) to the goal"
echo "  sequence/path.json      the planned path (contracts/path.schema.json)"
echo "  sequence/frames.jsonl, summary.json, map.ply, map.bt (OctoMap)"
echo
echo "map with track and planned path: $(pwd)/$out/sequence/map.png"
echo "planned path:                    $(pwd)/$out/sequence/path.json"
