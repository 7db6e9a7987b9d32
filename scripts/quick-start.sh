#!/usr/bin/env bash
# First of the two Quick start commands: install what is missing, build
# Spall (Release) and run the embedded default scene.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-dependencies.sh"
"$here/scripts/build.sh"
cd "$here"
"$here/build/spall"
