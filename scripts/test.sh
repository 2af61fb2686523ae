#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite (OpenCL tests on PoCL when an
# OpenCL device exists, fallback tests always). Ends with how many tests ran on each backend.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh

# Where an OpenCL device exists (PoCL here and in CI), OpenCL tests must run, not skip.
if command -v clinfo >/dev/null && clinfo -l 2>/dev/null | grep -q "Device"; then
  export UAV_REQUIRE_OPENCL=1
fi
export UAV_DATA_DIR="${UAV_DATA_DIR:-$(pwd)/../shared/data}"
# Where the shared data exists (CI), a test that skips for missing data fails instead; a fresh
# clone without ../shared still passes, with those tests reported as skipped.
if [ -d "$UAV_DATA_DIR" ]; then
  export UAV_REQUIRE_DATA=1
fi

jobs=$(nproc 2>/dev/null || echo 2)
rc=0
(cd build && ctest -j"$jobs" --output-on-failure --output-junit ctest-results.xml) || rc=$?
if [ "${UAV_REQUIRE_OPENCL:-0}" = 1 ]; then
  python3 scripts/test_summary.py --profile device build/ctest-results.xml || rc=1
  # The GPU configuration of every kernel (vector width 4, aligned vectors, the columns layout,
  # the tiled matcher) on the same device (PoCL in CI): the OpenCL suites (suite names contain
  # "OpenCL") again, still bit for bit against the fallback. The closed-loop flights
  # (SitlOpenCL.*) stay out: they ran on PoCL above, and their pass depends on the frame rate
  # that PoCL reaches with kernels configured for a GPU while other tests share the cores
  # (1.9 fans a second, 0.60 m from the wall, in one such run), not on the kernels' answers.
  (cd build && UAV_OPENCL_PROFILE=gpu ctest -j"$jobs" -R '^[A-Za-z0-9_]*OpenCL[A-Za-z0-9_]*\.' \
    -E '^Sitl' \
    --output-on-failure --output-junit ctest-gpu-profile.xml) || rc=$?
  python3 scripts/test_summary.py --profile gpu build/ctest-gpu-profile.xml || rc=1
else
  python3 scripts/test_summary.py build/ctest-results.xml || rc=1
fi
exit $rc
