#!/usr/bin/env bash
# Builds the libFuzzer targets (clang++, ASan + UBSan) into ./build-fuzz and runs each for
# N seconds (default 60): scripts/fuzz.sh [seconds] [target...]. Corpora grow under
# build-fuzz/corpus/<target>, seeded from fuzz/seeds/<target> and the kept crashing inputs in
# tests/fuzz_regressions/<target>; new crashing inputs land in build-fuzz/crashes/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_calibration fuzz_poses fuzz_pfm fuzz_stereo fuzz_mono fuzz_mavlink)
jobs=$(nproc 2>/dev/null || echo 2)
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang++ with libFuzzer (apt-get install clang)" >&2; exit 2; }
# -O1 -g1: libFuzzer's recommended optimisation, line tables for the reports; ccache when present.
launcher=$(command -v ccache || true)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" \
  -DUAV_SANITIZE=fuzzer-no-link,address,undefined -DUAV_BUILD_FUZZ=ON -DUAV_BUILD_TESTS=OFF \
  -DUAV_BUILD_BENCH=OFF -DUAV_WITH_OPENCL=ON >/dev/null
cmake --build build-fuzz -j"$jobs" --target "${targets[@]}"
# Leak checking stays on: the readers own nothing that outlives a call.
rc=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  echo "== $t: ${seconds} s"
  "build-fuzz/fuzz/$t" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" \
    $(ls -d "fuzz/seeds/$t" "tests/fuzz_regressions/$t" 2>/dev/null) 2>&1 |
    grep -E "^#[0-9]+.*DONE|ERROR|SUMMARY|artifact|Done [0-9]+ runs" || true
  [ -z "$(ls -A "build-fuzz/crashes/$t")" ] || { echo "$t: crashing inputs in build-fuzz/crashes/$t"; rc=1; }
done
exit $rc
