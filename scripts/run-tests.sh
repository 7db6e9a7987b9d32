#!/usr/bin/env bash
# Second Quick start command: build if needed, then run the test suite
# (every test except those labelled "long", which are validation runs).
# Extra arguments go to ctest, e.g. -R wave or -L long.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-dependencies.sh"
"$here/scripts/build.sh"
cd "$here/build"
if [ $# -eq 0 ]; then
  exec ctest --output-on-failure -j "$(nproc)" -LE long
else
  exec ctest --output-on-failure "$@"
fi
