#!/usr/bin/env bash
# Smoke run of benchmarks/scene_summaries.py (so that it cannot rot): run one
# small shipped scene twice with the same binary, the comparison must be
# clean (a run is deterministic); then change one number of one summary by
# 1e-9 relative, and the comparison must fail.
set -euo pipefail
spall=$1
source_dir=$2
script=$source_dir/benchmarks/scene_summaries.py
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for run in a b; do
  python3 "$script" run --binary "$spall" --out "$work/$run" \
    --scenes wave-bar-efg-2d --set "Output/Write particles=false"
done
python3 "$script" compare "$work/a" "$work/b"
python3 - "$work/b/wave-bar-efg-2d/summary.json" <<'PY'
import json, sys
with open(sys.argv[1]) as f:
    s = json.load(f)
s['kinetic_energy'] *= 1 + 1e-9
with open(sys.argv[1], 'w') as f:
    json.dump(s, f)
PY
if python3 "$script" compare "$work/a" "$work/b"; then
  echo "scene_summaries_smoke: a changed number was not found" >&2
  exit 1
fi
echo "scene_summaries_smoke: passed"
