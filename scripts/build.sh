#!/usr/bin/env bash
# Configure (Release) and build Spall with its tests and benchmarks in
# ./build. Safe to run again: only what changed is rebuilt (ccache helps
# after a clean).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
jobs=${SPALL_BUILD_JOBS:-$(nproc)}
# ccache hits across clones and worktrees: paths relative to the checkout.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$here}
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release > "$here/build-configure.log" 2>&1 || {
  cat "$here/build-configure.log"; exit 1; }
cmake --build "$here/build" -j "$jobs"
