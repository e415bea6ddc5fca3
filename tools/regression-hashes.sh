#!/usr/bin/env bash
# Regenerates what the regression tests compare against, for every scene in scenes/: the SHA-256 of
# the states.csv that `vipro run SCENE --no-render` writes (tests/regression/hashes.txt) and its
# metrics.json (tests/regression/metrics/<scene>.json, compared field by field). Run it only when
# an issue changes outputs on purpose, and say which in the commit (the scenes listed in
# tests/regression/pending.txt are left out):
#   tools/regression-hashes.sh build/release/vipro
set -euo pipefail
cd "$(dirname "$0")/.."
vipro=$(realpath "${1:-build/release/vipro}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
golden=tests/regression/metrics
rm -rf "$golden"
{
  echo "# scene  sha256(states.csv) -- written by tools/regression-hashes.sh"
  find scenes -name '*.toml' | LC_ALL=C sort | while read -r scene; do
    # a scene whose target is not met yet (tests/regression/pending.txt) is no regression scene
    if grep -q "^$scene[[:space:]]" tests/regression/pending.txt; then continue; fi
    "$vipro" run "$scene" --no-render --quiet --out "$work/out" >/dev/null 2>&1 || [ $? -eq 1 ]
    states=-  # a scene with output.states = false writes none
    [ -f "$work/out/states.csv" ] && states=$(sha256sum "$work/out/states.csv" | cut -d' ' -f1)
    stem=${scene#scenes/}
    mkdir -p "$golden/$(dirname "$stem")"
    cp "$work/out/metrics.json" "$golden/${stem%.toml}.json"
    echo "$scene $states"
    rm -rf "$work/out"
  done
} > "$work/hashes.txt"
mv "$work/hashes.txt" tests/regression/hashes.txt
