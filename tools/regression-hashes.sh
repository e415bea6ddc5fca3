#!/usr/bin/env bash
# Prints tests/regression/hashes.txt: for every scene in scenes/, the SHA-256 of the states.csv and
# metrics.json that `vipro run SCENE --no-render` writes. Regenerate it only when an issue changes
# outputs on purpose, and say so in the commit:
#   tools/regression-hashes.sh build/release/vipro > tests/regression/hashes.txt
set -euo pipefail
cd "$(dirname "$0")/.."
vipro=${1:-build/release/vipro}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# scene  sha256(states.csv)  sha256(metrics.json) -- written by tools/regression-hashes.sh"
find scenes -name '*.toml' | LC_ALL=C sort | while read -r scene; do
  "$vipro" run "$scene" --no-render --quiet --out "$work/out" >/dev/null 2>&1 || [ $? -eq 1 ]
  states=-  # a scene with output.states = false writes none
  [ -f "$work/out/states.csv" ] && states=$(sha256sum "$work/out/states.csv" | cut -d' ' -f1)
  metrics=$(sha256sum "$work/out/metrics.json" | cut -d' ' -f1)
  echo "$scene $states $metrics"
  rm -rf "$work/out"
done
