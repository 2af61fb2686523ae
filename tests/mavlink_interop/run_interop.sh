#!/usr/bin/env bash
# ctest MavlinkInterop.NodeMavlinkDecodesFrames: uavision writes MAVLink frames, node-mavlink
# (installed into WORK_DIR from package-lock.json on first use) decodes and checks them.
# Usage: run_interop.sh WRITER WORK_DIR SOURCE_DIR. Exit 77 = skipped (no Node.js / npm).
set -euo pipefail
writer=$1 work=$2 src=$3
bash "$src/install_node_mavlink.sh" "$work" "$src" || exit $?
cp "$src/check.mjs" "$work/"
"$writer" "$work"
node "$work/check.mjs" "$work/frames.bin" "$work/expected.json"
