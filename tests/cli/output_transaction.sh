#!/bin/sh
# A run is a transaction on its output folder (docs/outputs.md): each case below prints what
# it checks and exits non-zero when vipro does otherwise.
#   output_transaction.sh VIPRO WORKDIR CASE
set -u
vipro=$1
work=$2/transaction-$3
rm -rf "$work" "$work".* "$(dirname "$work")/.$(basename "$work")".*
mkdir -p "$work"
out=$work/out
fail() { echo "FAIL: $*"; exit 1; }
sums() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs sha256sum); }
small="--set render.width=160 --set render.height=96 --set steps=300"

case $3 in
interrupted)  # an interrupted run leaves every earlier output byte for byte
  "$vipro" run --quiet $small --out "$out" || fail "the first run failed"
  [ -f "$out/video.mp4" ] && [ -d "$out/frames" ] || fail "the first run wrote no video or frames"
  sums "$out" > "$work/before"
  timeout --preserve-status -s INT 2 "$vipro" run --quiet $small --set seed=5 --set steps=1000000 \
    --set render.every=50 --out "$out" 2> "$work/err"
  rc=$?
  cat "$work/err"
  [ $rc -eq 130 ] || fail "exit $rc, expected 130"
  sums "$out" > "$work/after"
  cmp -s "$work/before" "$work/after" || { diff "$work/before" "$work/after"; fail "the earlier outputs changed"; }
  ls -A "$(dirname "$out")" | grep staging && { ls -laR "$(dirname "$out")"/.*staging*; fail "a staging folder was left"; }
  echo "earlier outputs unchanged after SIGINT" ;;
stale)  # a run leaves only its own outputs: nothing of an earlier, different run
  "$vipro" run --quiet $small --out "$out" || fail "the first run failed"
  "$vipro" run --quiet --no-render --set physics.enabled=false --out "$out" || fail "the second run failed"
  for f in robots.csv video.mp4 frames states.png; do
    [ -e "$out/$f" ] && fail "$f of the earlier run is still there"
  done
  [ -f "$out/states.csv" ] && [ -f "$out/metrics.json" ] || fail "the second run's outputs are missing"
  echo "only the second run's outputs remain" ;;
foreign)  # a folder that holds files vipro did not write is refused, and left alone
  echo mine > "$work/notes.txt"
  "$vipro" run --quiet --no-render --out "$work" 2> "$work.err"
  rc=$?
  cat "$work.err"
  [ $rc -eq 2 ] || fail "exit $rc, expected 2"
  grep -q "holds 'notes.txt', which vipro did not write" "$work.err" || fail "the message does not name notes.txt"
  [ "$(ls -A "$work")" = "notes.txt" ] || fail "the folder was changed"
  echo "refused, folder untouched" ;;
concurrent)  # a second run into a folder that a run is writing fails at once, with a message
  "$vipro" run --quiet --no-render --set network.agents=100000 --set steps=1000000 --set physics.enabled=false \
    --set output.states=false --out "$out" &
  first=$!
  sleep 2  # the first run holds the lock by then, even under ASan on a loaded machine
  "$vipro" run --quiet --no-render --out "$out" 2> "$work/err"
  rc=$?
  kill -INT $first; wait $first
  cat "$work/err"
  [ $rc -eq 1 ] || fail "the second run exited $rc, expected 1"
  grep -q "another vipro run is writing into this folder" "$work/err" || fail "no message about the other run"
  echo "the second run was refused" ;;
root)  # the root folder is never an output folder
  "$vipro" run --quiet --no-render --out / 2> "$work/err"
  rc=$?
  cat "$work/err"
  [ $rc -ne 0 ] || fail "a run into / succeeded"
  grep -q "cannot be the output folder\|which vipro did not write" "$work/err" || fail "no message"
  echo "refused" ;;
killed)  # kill -9 at several points of a run: the earlier outputs stay byte for byte; the next run
         # clears what the killed one left (its staging folder) and nothing else beside --out changed
  "$vipro" run --quiet $small --out "$out" || fail "the first run failed"
  sums "$out" > "$work.sums-before"
  ls -A "$work" > "$work.beside-before"
  for at in 0.2 0.7 1.5; do
    "$vipro" run --quiet $small --set seed=5 --set steps=1000000 --set render.every=50 --out "$out" 2>/dev/null &
    pid=$!
    sleep $at
    kill -9 $pid; wait $pid 2>/dev/null
    sums "$out" > "$work.sums-after"
    cmp -s "$work.sums-before" "$work.sums-after" || { diff "$work.sums-before" "$work.sums-after"; fail "kill -9 after ${at}s changed the earlier outputs"; }
  done
  "$vipro" run --quiet $small --set steps=10 --out "$out" || fail "the run after the kills failed"
  ls -A "$work" | grep -q staging && fail "the killed runs' staging folders were not cleared"
  ls -A "$work" > "$work.beside-after"
  cmp -s "$work.beside-before" "$work.beside-after" || { diff "$work.beside-before" "$work.beside-after"; fail "beside --out changed"; }
  echo "earlier outputs unchanged after kill -9 at 0.2, 0.7 and 1.5 s; the next run cleared the staging" ;;
file-limit)  # a run that hits the file size limit (ulimit -f) leaves the earlier outputs as they were
  "$vipro" run --quiet $small --out "$out" || fail "the first run failed"
  sums "$out" > "$work/before"
  ( ulimit -f 100; exec "$vipro" run --quiet --set render.width=640 --set render.height=360 --set steps=400 \
      --set render.every=1 --out "$out" ) 2> "$work/err"
  rc=$?
  cat "$work/err"
  [ $rc -ne 0 ] || fail "the run succeeded under ulimit -f 100"
  grep -q "File too large" "$work/err" || fail "no message about the file size limit"
  grep -q "staging" "$work/err" && fail "the message names the hidden staging folder"
  sums "$out" > "$work/after"
  cmp -s "$work/before" "$work/after" || { diff "$work/before" "$work/after"; fail "the earlier outputs changed"; }
  echo "earlier outputs unchanged after a write failed" ;;
planted)  # a symbolic link planted where a staging name or a temporary name could be is never followed
  echo precious > "$work/victim"
  for name in ".out.AAAAAA.staging" ".out.lock.tmp" "out.incomplete"; do ln -s "$work/victim" "$work/$name"; done
  "$vipro" run --quiet --no-render --set steps=10 --out "$out" 2> "$work/err"
  cat "$work/err"
  [ "$(cat "$work/victim")" = precious ] || fail "the victim file was written through a planted link"
  [ -L "$out" ] && fail "the output folder became a link"
  echo "planted links not followed" ;;
*) fail "unknown case $3" ;;
esac
