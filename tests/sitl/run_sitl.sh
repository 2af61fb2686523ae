#!/usr/bin/env bash
# ctest SitlOpenCL.* / SitlFallback.*: the closed loop - the node-mavlink simulated autopilot
# (sitl.mjs) flies a course while `uavision fly --sim` renders it at the reported pose and sends
# the obstacle fan back, over UDP on 127.0.0.1. Bounded: the autopilot gives up after
# UAV_SITL_SECONDS (default 40) and kills uavision; ctest's TIMEOUT backs it up.
# Usage: run_sitl.sh UAVISION WORK_DIR SOURCE_DIR COURSE.json opencl|fallback
# Exit 77 = skipped (no Node.js / npm, or no OpenCL device for the OpenCL run outside CI).
set -euo pipefail
uavision=$1 work=$2 src=$3 course=$4 backend=$5
interop="$src/../mavlink_interop"
bash "$interop/install_node_mavlink.sh" "$work" "$interop" || exit $?
cp "$src/sitl.mjs" "$work/"
if [ "$backend" = opencl ] && ! (command -v clinfo >/dev/null && clinfo -l 2>/dev/null | grep -q Device); then
  if [ "${UAV_REQUIRE_OPENCL:-0}" = 1 ]; then
    echo "FAIL: UAV_REQUIRE_OPENCL=1 but clinfo lists no OpenCL device"
    exit 1
  fi
  echo "SKIP: no OpenCL device (clinfo lists none)"
  exit 77
fi
name=$(basename "$course" .json)
out="$work/$name-$backend"
rm -rf "$out"
strict=()
[ "$backend" = opencl ] && strict=(--strict)
node "$work/sitl.mjs" "$src/$course" "$out" "$uavision" --backend "$backend" "${strict[@]}" \
  --mavlink-height-band 0.5
