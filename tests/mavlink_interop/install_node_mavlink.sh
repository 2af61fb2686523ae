#!/usr/bin/env bash
# Installs the pinned node-mavlink (tests/mavlink_interop/package-lock.json) into WORK_DIR once;
# shared by the node-mavlink interop test and the closed-loop SITL test.
# Usage: install_node_mavlink.sh WORK_DIR SOURCE_DIR. Exit 77 = skipped (no Node.js / npm).
set -euo pipefail
work=$1 src=$2
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: Node.js ('node') not found; install nodejs and npm to run the node-mavlink tests"
  exit 77
fi
mkdir -p "$work"
cp "$src/package.json" "$src/package-lock.json" "$work/"
stamp="$work/node_modules/.uavision-package-lock.json"
if ! cmp -s "$src/package-lock.json" "$stamp"; then
  if ! command -v npm >/dev/null 2>&1; then
    echo "SKIP: node found but 'npm' is not, and $work/node_modules is not installed"
    exit 77
  fi
  echo "installing node-mavlink into $work (npm ci)"
  if ! (cd "$work" && npm ci --no-audit --no-fund --loglevel=error); then
    echo "FAIL: 'npm ci' in $work failed (the npm registry must be reachable once)"
    exit 1
  fi
  cp "$src/package-lock.json" "$stamp"
fi
