#!/usr/bin/env bash
# Soak test of `uavision sequence`: memory and speed stay flat over a long flight. Renders a
# 2000-frame flight through an obstacle course once (320x240, kept in $SOAK_DIR for reruns),
# runs the stereo sequence with a goal over its first 200 and over all 2000 frames, and
# compares peak RSS (summary.json peak_rss_mb, and /usr/bin/time -v where installed) and the
# frame rate over the first and last 10 % of the frames. Fails when the long run's peak RSS is
# more than 10 % above the short run's.
#   SOAK_DIR (default soak-out), SOAK_FRAMES (2000), SOAK_SHORT (200), UAV (the CLI binary).
set -euo pipefail
cd "$(dirname "$0")/.."
uav=${UAV:-build/apps/uavision/uavision}
dir=${SOAK_DIR:-soak-out}
frames=${SOAK_FRAMES:-2000}
short=${SOAK_SHORT:-200}
[ -x "$uav" ] || bash scripts/build.sh
flight="$dir/flight"
have=0
[ -d "$flight/left" ] && have=$(find "$flight/left" -name '*.png' | wc -l)
if [ ! -s "$flight/poses.txt" ] || [ "$have" -ne "$frames" ]; then
  echo "== rendering a $frames-frame flight (320x240) into $flight (once; takes minutes)"
  rm -rf "$flight"
  "$uav" synth --sequence "$frames" --size 320x240 --focal 225 --seed 21 --out "$flight"
fi
# The course's path ends at z = 1.5 m/s * frames / 20 fps; the goal lies there (clipped to the
# map window while the vehicle is far from it).
goal="1.2,0,$(( frames * 3 / 40 ))"
run() {
  local n=$1 out="$dir/run$1"
  local timer=()
  [ -x /usr/bin/time ] && timer=(/usr/bin/time -v -o "$dir/time$n.txt")
  echo "== uavision sequence over $n frames"
  "${timer[@]}" "$uav" sequence --calib "$flight/calib.yaml" --left-dir "$flight/left" \
    --right-dir "$flight/right" --poses "$flight/poses.txt" --poses-frame camera --up 0,-1,0 \
    --goal "$goal" --max-frames "$n" --backend fallback --out "$out"
}
run "$short"
run "$frames"
python3 - "$dir" "$short" "$frames" <<'PY'
import json, os, re, sys
d, short, long_ = sys.argv[1], sys.argv[2], sys.argv[3]
def summary(n):
    s = json.load(open(f"{d}/run{n}/summary.json"))
    t = f"{d}/time{n}.txt"
    if os.path.exists(t):
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(t).read())
        s["time_v_rss_mb"] = int(m.group(1)) / 1024 if m else None
    return s
a, b = summary(short), summary(long_)
for n, s in ((short, a), (long_, b)):
    lat = s["latency_ms"]
    print(f"{n:>5} frames: peak RSS {s['peak_rss_mb']:.1f} MiB (time -v: {s.get('time_v_rss_mb')}),"
          f" fps {s['fps']:.1f} (first 10 % {s['fps_first_10pct']:.1f}, last 10 %"
          f" {s['fps_last_10pct']:.1f}), map+plan p50 {lat['map']['p50'] + lat['plan']['p50']:.2f}"
          f" ms, map {s['map']['memory_bytes'] / 2**20:.1f} MiB, path found {s['path_found']}")
ratio = b["peak_rss_mb"] / a["peak_rss_mb"]
print(f"peak RSS {long_} / {short} frames: {ratio:.3f} (bound 1.10)")
sys.exit(0 if ratio <= 1.10 else 1)
PY
