#!/usr/bin/env bash
# Soak of `uavision fly --sim`: the node-mavlink simulated autopilot (tests/sitl/sitl.mjs) is
# killed half way and restarted 5 s later while fly keeps running. Passes when fly ends by
# itself with exit 0, its resident memory at the end is within 10 % of the memory after the
# first minute, and its link counters show the restart (received messages after the restart,
# autopilot_restarts >= 1). Usage: scripts/soak_fly.sh [SECONDS (default 600)] [fly options...]
# Needs a build (scripts/build.sh) and node-mavlink (installed as for the SITL ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
work=build/soak_fly
bash tests/mavlink_interop/install_node_mavlink.sh "$work" tests/mavlink_interop
cp tests/sitl/sitl.mjs "$work/"
port=$((20000 + RANDOM % 20000))
course=tests/sitl/course_wall.json
start_autopilot() {
  UAV_SITL_PORT=$port node "$work/sitl.mjs" "$course" "$work" - >"$work/autopilot.log" 2>&1 &
  ap=$!
}
start_autopilot
trap 'kill $ap 2>/dev/null || true' EXIT
build/apps/uavision/uavision fly --sim "$course" --mavlink "udp:127.0.0.1:$port" \
  --duration "$seconds" --out "$work/out" --mavlink-height-band 0.5 "$@" 2>"$work/fly.log" &
fly=$!
sleep $((seconds / 2))
kill -9 "$ap"
echo "soak: autopilot killed at $((seconds / 2)) s"
sleep 5
start_autopilot
echo "soak: autopilot restarted"
rc=0
wait "$fly" || rc=$?
python3 - "$work/out/summary.json" "$rc" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); rc = int(sys.argv[2]); m = s["mavlink"]
first, last = s["rss_after_1min_mb"], s["rss_mb"]
growth = (last - first) / first if first else None
print(f"soak: exit {rc}, {s['wall_s']:.0f} s, {s['processed']} frames, "
      f"{m['obstacle_distance_hz']:.1f} fans/s, rss {first} -> {last:.1f} MiB "
      f"({'n/a' if growth is None else f'{100 * growth:+.1f} %'}), "
      f"received {m['received']}, restarts {m['autopilot_restarts']}, "
      f"send errors {m['send_errors']}, p99 capture-to-send "
      f"{s['latency_ms']['capture_to_send']['p99']:.0f} ms")
ok = rc == 0 and growth is not None and growth <= 0.10 and m["autopilot_restarts"] >= 1
sys.exit(0 if ok else 1)
PY
