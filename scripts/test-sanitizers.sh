#!/usr/bin/env bash
# Sanitizer builds of the test suite: AddressSanitizer + UBSan (build-asan: fallback suites,
# file I/O, CLI bad input, fuzz regressions, OpenCL on PoCL) and ThreadSanitizer (build-tsan:
# shared-runtime, concurrency, scheduler and determinism tests). Fails on any report.
#   scripts/test-sanitizers.sh           both
#   scripts/test-sanitizers.sh --asan    ASan + UBSan only
#   scripts/test-sanitizers.sh --tsan    TSan only
# Prints each part's build and test times.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
run_asan=1
run_tsan=1
case "${1:-}" in
  --asan) run_tsan=0 ;;
  --tsan) run_asan=0 ;;
  "") ;;
  *) echo "usage: $0 [--asan|--tsan]" >&2; exit 2 ;;
esac
export UAV_DATA_DIR="${UAV_DATA_DIR:-$(pwd)/../shared/data}"
# Where an OpenCL device exists, the OpenCL tests must run, not skip (as in scripts/test.sh).
if command -v clinfo >/dev/null && clinfo -l 2>/dev/null | grep -q "Device"; then
  export UAV_REQUIRE_OPENCL=1
fi

# -O1 -g1: a third less compile time than -O2 -g, line tables enough for the reports.
build() {  # build <dir> <sanitizers> <targets...>
  local dir=$1 san=$2
  shift 2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache || true)" -DUAV_WERROR=ON \
    -DUAV_SANITIZE="$san" -DUAV_BUILD_BENCH=OFF >/dev/null
  cmake --build "$dir" -j"$jobs" --target "$@"
}

rc=0
summary=()
if [ "$run_asan" = 1 ]; then
  # --- AddressSanitizer + UndefinedBehaviorSanitizer -------------------------------------
  # detect_leaks=0: PoCL (and the LLVM it JIT-compiles kernels with) keeps its device, program
  #   caches and compiler state in globals never freed at exit; LeakSanitizer reports them as
  #   leaks inside libpocl / libLLVM. uavision's own leaks are still caught by ASan's heap
  #   checks on use and by the fuzz runs (scripts/fuzz.sh, leak checking on, no OpenCL).
  # halt_on_error / abort_on_error: the first report fails the test.
  export ASAN_OPTIONS="detect_leaks=0:halt_on_error=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The closed-loop SITL runs (Sitl*) are timed flights: ASan's slowdown would fail them on
  # speed, not on memory. The MAVLink parser and links run under ASan in Mavlink*.
  asan_tests='Fallback|^Calibration|^Poses|^Formats|^Rectification|^Mavlink|^Cli\.|^Runtime|OpenCL|^BadInput|^FuzzRegressions|^Determinism'
  start=$(date +%s)
  build build-asan address,undefined uav_core_tests uav_tests
  built=$(date +%s)
  (cd build-asan && ctest -j"$jobs" --output-on-failure -R "$asan_tests" -E "^CliOpenCL|^CliMono|^MavlinkInterop|^Sitl") || rc=1
  end=$(date +%s)
  summary+=("asan+ubsan: build $((built - start)) s, tests $((end - built)) s")
fi

if [ "$run_tsan" = 1 ]; then
  # --- ThreadSanitizer -------------------------------------------------------------------
  # Reports inside third-party code only are suppressed; each entry in tests/tsan.supp says why.
  # ignore_noninstrumented_modules=1: accesses made inside uninstrumented libraries (OpenCV,
  # TBB, PoCL, GDAL) are not checked; see tests/tsan.supp for the false reports they give.
  export TSAN_OPTIONS="suppressions=$(pwd)/tests/tsan.supp:halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1"
  tsan_tests='Concurrency|ConcurrentCallsAgree|ResultDoesNotDependOnThreads|DeviceFaults|^MonoScheduler|^Determinism|^ParallelBands'
  start=$(date +%s)
  build build-tsan thread uav_core_tests uav_thread_tests
  built=$(date +%s)
  (cd build-tsan && ctest -j"$jobs" --output-on-failure -R "$tsan_tests") || rc=1
  end=$(date +%s)
  summary+=("tsan: build $((built - start)) s, tests $((end - built)) s")
fi
printf '%s\n' "${summary[@]}"
exit $rc
