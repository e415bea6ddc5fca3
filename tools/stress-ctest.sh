#!/usr/bin/env bash
# Runs `ctest --preset release` N times in a row beside a CPU load, and stops at the first failure:
# the tests that fail only on a loaded machine (an abort 1 run in 10, a race) show up here, not in
# a single quiet run. Speed is not checked: no test has a time limit.
#   tools/stress-ctest.sh                          # the whole suite, 30 times
#   tools/stress-ctest.sh -n 30 -- -R 'python|interrupt|sweep|SIGINT|signal'
#   tools/stress-ctest.sh -n 5 -- -L validation    # anything after -- goes to ctest
# The load is `stress --cpu C` (Debian's stress, tools/install-deps.sh), or C shell busy loops when
# stress is missing; C defaults to the machine's cores (-c C to change it). Prints how many runs
# passed; exits 0 when all N did, 1 at the first failing run (its output kept in a log it names).
set -euo pipefail
cd "$(dirname "$0")/.."

runs=30
cpus=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    -n) runs=$2; shift 2 ;;
    -c) cpus=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "stress-ctest: unknown option $1 (ctest's options go after --)" >&2; exit 2 ;;
  esac
done
case "$runs$cpus" in
  *[!0-9]*) echo "stress-ctest: -n and -c take whole numbers" >&2; exit 2 ;;
esac
[ -d build/release ] || { echo "stress-ctest: no build/release: cmake --preset release && cmake --build --preset release" >&2; exit 2; }

loaders=()
stop_load() {
  for pid in "${loaders[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${loaders[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop_load EXIT
trap 'exit 130' INT TERM
if command -v stress >/dev/null; then
  stress --cpu "$cpus" >/dev/null 2>&1 &
  loaders+=($!)
else
  for _ in $(seq "$cpus"); do
    sh -c 'while :; do :; done' &
    loaders+=($!)
  done
fi

log=$(mktemp "${TMPDIR:-/tmp}/stress-ctest.XXXXXX.log")
passed=0
for run in $(seq "$runs"); do
  if ctest --preset release --output-on-failure --no-tests=error "$@" >"$log" 2>&1; then
    passed=$((passed + 1))
    echo "run $run of $runs: passed ($(grep -Eo '[0-9]+ tests failed out of [0-9]+' "$log" | tail -1))"
  else
    echo "run $run of $runs: FAILED; $passed passed before it; ctest's output: $log" >&2
    grep -E '^\s*[0-9]+ - |\*\*\*|Failed|Subprocess aborted' "$log" | head -20 >&2 || true
    exit 1
  fi
done
rm -f "$log"
echo "$passed of $runs runs passed beside a load of $cpus CPUs"
