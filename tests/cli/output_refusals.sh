#!/bin/sh
# vipro never damages what it did not write (docs/outputs.md, issue 27): each case below plants
# something of the user's where vipro writes, checks the exit code and the message, and that the
# user's things are byte for byte as they were. Exits non-zero when vipro does otherwise.
#   output_refusals.sh VIPRO WORKDIR CASE [FAKE_FFMPEG_DIR]
set -u
vipro=$1
work=$2/refusal-$3
rm -rf "$work" "$work".*
mkdir -p "$work"
out=$work/out
scene=$(dirname "$0")/../../scenes/paper/01-constant-d00.toml
fail() { echo "FAIL: $*"; exit 1; }
# every entry under a folder with its kind and content: what must not change
state() { (cd "$1" && find . | LC_ALL=C sort | while read -r f; do
  if [ -f "$f" ] && [ ! -L "$f" ]; then echo "f $f $(sha256sum < "$f" | cut -d' ' -f1)"; else echo "$(stat -c %F "$f") $f"; fi
done); }
quick="--quiet --no-render --set steps=50"
# runs vipro with its stderr in $work.err; expects exit $1 and stderr matching $2
expect() {
  want=$1 pattern=$2
  shift 2
  "$@" 2> "$work.err"
  rc=$?
  cat "$work.err"
  [ $rc -eq "$want" ] || fail "exit $rc, expected $want: $*"
  grep -q -- "$pattern" "$work.err" || fail "stderr does not say '$pattern'"
  grep -q "internal error" "$work.err" && fail "an internal error"
  return 0
}
# runs the same refusal and checks nothing under $work changed
untouched() {
  state "$work" > "$work.before"
  expect "$@"
  state "$work" > "$work.after"
  cmp -s "$work.before" "$work.after" || { diff "$work.before" "$work.after"; fail "the folder changed"; }
  ls -A "$work" | grep -q staging && fail "a staging folder was left"
  return 0
}

case $3 in
frames)  # a file the user put into frames/ of an earlier run
  "$vipro" run --quiet --set steps=40 --set render.width=160 --set render.height=96 --set render.every=4 \
    --out "$out" 2>/dev/null
  [ -d "$out/frames" ] || fail "the first run wrote no frames"
  echo mine > "$out/frames/notes.txt"
  untouched 2 "holds 'frames/notes.txt', which vipro did not write" "$vipro" run $quick --out "$out"
  echo "refused, frames/notes.txt kept" ;;
kind)  # a folder named like an output, where vipro wrote a file
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  rm "$out/metrics.json" && mkdir "$out/metrics.json" && echo mine > "$out/metrics.json/notes.txt"
  untouched 2 "holds 'metrics.json' as a folder, where vipro wrote a file" "$vipro" run $quick --out "$out"
  echo "refused, the folder metrics.json kept" ;;
tmp)  # a top-level .anything.tmp of the user's
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  echo mine > "$out/.notes.tmp"
  untouched 2 "holds '.notes.tmp', which vipro did not write" "$vipro" run $quick --out "$out"
  echo "refused, .notes.tmp kept" ;;
no-manifest)  # files named like outputs that vipro did not write (no manifest)
  mkdir "$out" && echo '{}' > "$out/metrics.json"
  untouched 2 "holds 'metrics.json', which vipro did not write (the folder has no .vipro-manifest)" \
    "$vipro" run $quick --out "$out"
  echo "refused, metrics.json kept" ;;
manifest-escape)  # a manifest naming something outside the folder is not one vipro wrote
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  echo precious > "$work/victim"
  echo "f ../victim" >> "$out/.vipro-manifest"
  untouched 2 "its .vipro-manifest is not one vipro wrote (line" "$vipro" run $quick --out "$out"
  echo "refused, ../victim kept" ;;
rerun)  # what vipro wrote is replaced, plot's figures included; nothing else is left
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  "$vipro" plot "$out" --quiet || fail "plot failed"
  grep -q "^f states.png$" "$out/.vipro-manifest" || fail "plot's figures are not in the manifest"
  "$vipro" run $quick --set physics.enabled=false --out "$out" || fail "the rerun failed"
  [ -e "$out/states.png" ] || [ -e "$out/robots.csv" ] && fail "the earlier run's files are still there"
  [ "$(ls -A "$work")" = "$(printf '.out.lock\nout')" ] || { ls -A "$work"; fail "something was left beside out"; }
  echo "the rerun replaced exactly what vipro wrote" ;;
during)  # a file written into the folder while the run goes: found at the swap, refused
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  state "$out" > "$work.first"
  "$vipro" run --quiet --no-render --set physics.enabled=false --set network.agents=100000 --set steps=100000 \
    --set output.states=false --out "$out" 2> "$work.err" &
  pid=$!
  until ls -A "$work" | grep -q staging; do sleep 0.1; done
  echo mine > "$out/notes.txt"
  kill -0 $pid 2>/dev/null || fail "the run ended before the file was written: make it longer"
  wait $pid
  rc=$?
  cat "$work.err"
  [ $rc -eq 2 ] || fail "exit $rc, expected 2"
  grep -q "holds 'notes.txt', which vipro did not write" "$work.err" || fail "the message does not name notes.txt"
  [ "$(cat "$out/notes.txt")" = mine ] || fail "notes.txt changed"
  rm "$out/notes.txt"
  state "$out" > "$work.now"
  cmp -s "$work.first" "$work.now" || { diff "$work.first" "$work.now"; fail "the earlier outputs changed"; }
  ls -A "$work" | grep -q staging && fail "a staging folder was left"
  echo "refused at the swap, notes.txt and the earlier outputs kept" ;;
read-only)  # a folder the user made read-only is not replaced
  "$vipro" run $quick --out "$out" || fail "the first run failed"
  chmod a-w "$out"
  untouched 2 "is read-only; vipro does not replace it" "$vipro" run $quick --out "$out"
  chmod u+w "$out"
  echo "refused, the read-only folder kept" ;;
incomplete)  # DIR.incomplete holding the user's files stays; the run's outputs go beside it
  fake=$4
  mkdir "$out.incomplete" && echo mine > "$out.incomplete/notes.txt"
  render="--set steps=40 --set render.width=160 --set render.height=96"
  PATH=$fake:/usr/bin:/bin "$vipro" run $render --out "$out" 2> "$work.err"
  rc=$?
  cat "$work.err"
  [ $rc -eq 1 ] || fail "exit $rc, expected 1"
  [ "$(ls -A "$out.incomplete")" = notes.txt ] || fail "out.incomplete changed"
  [ -f "$out.incomplete-2/metrics.json" ] || fail "the run's outputs are not in out.incomplete-2"
  grep -q "out.incomplete-2" "$work.err" || fail "the message does not say where the outputs are"
  # an incomplete folder vipro wrote is replaced by the next one
  PATH=$fake:/usr/bin:/bin "$vipro" run $render --set seed=9 --out "$out" 2>/dev/null
  grep -q '"seed": 9' "$out.incomplete-2/metrics.json" || fail "out.incomplete-2 was not replaced"
  ls "$work" | grep -q "incomplete-3" && fail "an out.incomplete-3 beside a replaceable one"
  ls -A "$work" | grep -q staging && fail "a staging folder was left"
  echo "out.incomplete kept, the run's outputs in out.incomplete-2" ;;
staging)  # a killed run's staging folder is cleared only when it holds outputs only
  mkdir "$work/.out.AAAAAA.staging" "$work/.out.BBBBBB.staging"
  echo mine > "$work/.out.AAAAAA.staging/notes.txt"
  echo "step" > "$work/.out.BBBBBB.staging/states.csv"
  mkdir "$work/.out.CCCCCC.staging.old" && echo "step" > "$work/.out.CCCCCC.staging.old/states.csv"
  "$vipro" run $quick --out "$out" || fail "the run failed"
  [ "$(cat "$work/.out.AAAAAA.staging/notes.txt")" = mine ] || fail "a user's file in a staging folder went"
  [ -e "$work/.out.BBBBBB.staging" ] && fail "a killed run's staging folder stayed"
  [ -e "$work/.out.CCCCCC.staging.old" ] && fail "a killed run's earlier outputs set aside stayed"
  # refusals and failures leave no staging folder
  echo mine > "$out/notes.txt"
  "$vipro" run $quick --out "$out" 2>/dev/null
  [ "$(ls -A "$work" | grep -c staging)" -eq 1 ] || { ls -A "$work"; fail "a staging folder was added"; }
  echo "stale staging cleared, the user's kept" ;;
not-regular)  # --out of every command: what exists and is not a regular file (or a folder vipro wrote)
  mkfifo "$work/fifo"
  untouched 2 "fifo: exists and is not a folder" "$vipro" run $quick --out "$work/fifo"
  untouched 2 "/dev/null: exists and is a device" "$vipro" sweep "$scene" --quiet --set physics.enabled=false \
    --vary seed=1:2 --out /dev/null
  [ -c /dev/null ] && [ ! -e /dev/null.partial ] || fail "/dev/null was replaced or a file put beside it"
  untouched 2 "fifo: exists and is a FIFO" "$vipro" sweep "$scene" --quiet --set physics.enabled=false \
    --vary seed=1:2 --out "$work/fifo"
  mkfifo "$work/s.summary.csv"
  untouched 2 "s.summary.csv: exists and is a FIFO" "$vipro" sweep "$scene" --quiet --set physics.enabled=false \
    --vary seed=1:2 --out "$work/s.csv"
  rm "$work/s.summary.csv"
  "$vipro" sweep "$scene" --quiet --set physics.enabled=false --vary seed=1:2 --out "$work/s.csv" || fail "sweep failed"
  untouched 2 "/dev/null: exists and is a device" "$vipro" plot "$work/s.csv" --x seed --y settled --out /dev/null
  mkfifo "$work/p.png"
  untouched 2 "p.png: exists and is a FIFO" "$vipro" plot "$work/s.csv" --x seed --y settled --out "$work/p"
  untouched 2 "exists and is not a folder" "$vipro" analyze "$scene" --map gain=0.1:0.5:2 --map delay=0:2:2 \
    --out "$work/fifo"
  mkdir "$work/a" && mkfifo "$work/a/stability.csv"
  untouched 2 "stability.csv: exists and is a FIFO" "$vipro" analyze "$scene" --map gain=0.1:0.5:2 \
    --map delay=0:2:2 --out "$work/a"
  echo "refused each, nothing replaced" ;;
sweep-folder)  # --out DIR/ of a sweep: a clear message, nothing made
  untouched 2 "newdir/ is a folder, expected a file name (as in .*newdir/sweep.csv)" "$vipro" sweep "$scene" \
    --quiet --set physics.enabled=false --vary seed=1:2 --out "$work/newdir/"
  [ -e "$work/newdir" ] && fail "newdir was made"
  echo "refused, nothing made" ;;
sweep-lock)  # two sweeps into one --out: the second fails at once, the first's files are its own
  long="--quiet --jobs 1 --set physics.enabled=false --set steps=200000 --vary seed=0:999"
  "$vipro" sweep "$scene" $long --out "$work/s.csv" 2>/dev/null &
  first=$!
  until [ -e "$work/s.csv.partial" ]; do sleep 0.1; done
  "$vipro" sweep "$scene" $long --out "$work/s.csv" 2> "$work.err"
  rc=$?
  kill -0 $first 2>/dev/null || fail "the first sweep ended before the second started: make it longer"
  kill -INT $first; wait $first
  cat "$work.err"
  [ $rc -eq 1 ] || fail "the second sweep exited $rc, expected 1"
  grep -q "another vipro run is writing this sweep's files" "$work.err" || fail "no message about the other sweep"
  [ -e "$work/s.csv" ] && fail "s.csv exists: a sweep that did not finish renamed it into place"
  echo "the second sweep was refused" ;;
plot-reads)  # plot RUN_DIR reads regular files only and quotes nothing of a file the user did not name
  "$vipro" run $quick --set physics.enabled=false --out "$out" || fail "the run failed"
  printf 'steps = "x\nSECRET-TOKEN-1234\n' > "$work/secret.txt"
  sed -i "s|\"source\": \"[^\"]*\"|\"source\": \"$work/secret.txt\"|" "$out/metrics.json"
  expect 0 "the scene .*secret.txt (named in metrics.json) did not load" "$vipro" plot "$out"
  grep -q SECRET "$work.err" && fail "plot quoted the file metrics.json names"
  sed -i 's|"steps": \([0-9]*\)|"steps": "many"|' "$out/metrics.json"
  expect 2 "metrics.json: is not a metrics.json vipro wrote" "$vipro" plot "$out"
  sed -i 's|"steps": "many"|"steps": 50|; s|"agents": \([0-9]*\)|"agents": -5|' "$out/metrics.json"
  expect 2 "metrics.json: is not a metrics.json vipro wrote (agents or steps out of range)" "$vipro" plot "$out"
  sed -i 's|"agents": -5|"agents": 6|; s|"steps": 50|"steps": "many"|' "$out/metrics.json"
  mv "$out/metrics.json" "$work/m.json"
  mkfifo "$out/metrics.json"
  expect 2 "metrics.json: is not a regular file" timeout 20 "$vipro" plot "$out"
  rm "$out/metrics.json" && mv "$work/m.json" "$out/metrics.json"
  sed -i 's|"steps": "many"|"steps": 50|' "$out/metrics.json"
  mv "$out/states.csv" "$work/states.csv" && mkfifo "$out/states.csv"
  expect 2 "states.csv: is not a regular file" timeout 20 "$vipro" plot "$out"
  mkfifo "$work/sweep.csv"
  expect 2 "sweep.csv: is not a regular file" timeout 20 "$vipro" plot "$work/sweep.csv" --x seed --y settled
  echo "FIFOs refused, nothing quoted" ;;
*) fail "unknown case $3" ;;
esac
