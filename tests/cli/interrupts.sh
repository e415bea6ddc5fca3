#!/bin/sh
# SIGINT and SIGTERM at each phase of a command (docs/outputs.md, "Interrupts"): exit 130, the
# earlier outputs byte for byte, nothing left behind. Each case waits for a marker of its phase
# (a file the fake ffmpeg writes, a file in the staging folder, CPU time spent) rather than a fixed
# time, and a watchdog kills a vipro that ignores the signal, which fails the case.
#   interrupts.sh VIPRO WORKDIR SLOW_FFMPEG_DIR CASE
set -u
vipro=$1
work=$2/interrupt-$4
fake=$3
rm -rf "$work" "$work.err"
mkdir -p "$work"
out=$work/out
# a failing case leaves no process behind: vipro, and the fake ffmpeg with its sleep
fail() {
  echo "FAIL: $*"
  [ -n "${pid:-}" ] && kill -KILL "$pid" 2> /dev/null
  if [ -f "$work/marker" ]; then
    encoder=$(cut -d' ' -f2 "$work/marker")
    pkill -KILL -P "$encoder" 2> /dev/null
    kill -KILL "$encoder" 2> /dev/null
  fi
  exit 1
}
sums() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs sha256sum); }
small="--set render.width=160 --set render.height=96 --set steps=300"
# how long a phase may take to begin, and vipro to end after the signal: bounds for a hang on a
# loaded machine (vipro needs well under a second), not a measure of speed
patience=120

# wait_file FILE: until FILE exists (a glob is allowed)
wait_file() {
  deadline=$(($(date +%s) + patience))
  until ls $1 > /dev/null 2>&1; do
    [ "$(date +%s)" -gt $deadline ] && fail "the phase's marker $1 did not appear in $patience s"
    kill -0 "$pid" 2> /dev/null || fail "vipro ended before its phase's marker $1 appeared"
    sleep 0.01
  done
}
# wait_cpu TICKS: until vipro has run TICKS hundredths of a second (it is then in its long phase)
wait_cpu() {
  deadline=$(($(date +%s) + patience))
  while [ "$(awk '{ print $14 + $15 }' /proc/$pid/stat 2> /dev/null || echo 0)" -lt "$1" ]; do
    [ "$(date +%s)" -gt $deadline ] && fail "vipro did not reach its long phase in $patience s"
    kill -0 "$pid" 2> /dev/null || fail "vipro ended before its long phase"
    sleep 0.01
  done
}
# signal_and_wait SIGNAL TARGET: sends it, and waits for vipro's exit (rc); a vipro still running
# $patience s later is killed, and the case fails
signal_and_wait() {
  kill -s "$1" -- "$2"
  (sleep $patience; kill -KILL "$pid" 2> /dev/null) > /dev/null 2>&1 &
  dog=$!
  wait "$pid"
  rc=$?
  kill "$dog" 2> /dev/null
  cat "$work.err"
  [ $rc -ne 137 ] || { pid=; fail "vipro ignored $1: still running $patience s later"; }
  [ $rc -eq 130 ] || fail "exit $rc after $1, expected 130"
}
# earlier_outputs: a finished run in $out, and its checksums
earlier_outputs() {
  "$vipro" run --quiet $small --set render.video=false --out "$out" || fail "the first run failed"
  sums "$out" > "$work/before"
}
# unchanged: the earlier outputs as they were, no staging folder or OUT.incomplete beside them
unchanged() {
  sums "$out" > "$work/after"
  cmp -s "$work/before" "$work/after" || { diff "$work/before" "$work/after"; fail "the earlier outputs changed"; }
  ls -A "$work" | grep -q "staging\|incomplete" && { ls -A "$work"; fail "a staging folder or OUT.incomplete was left"; }
}
# nothing_written: the interrupt was reported as such, and the work folder is still empty
nothing_written() {
  grep -q "interrupted: nothing was written" "$work.err" || fail "no message about the interrupt"
  [ -z "$(ls -A "$work")" ] || { ls -A "$work"; fail "something was written"; }
}
# encoder_gone: the fake ffmpeg (the pid in its marker) and its children were killed
encoder_gone() {
  encoder=$(cut -d' ' -f2 "$work/marker")
  kill -0 -- "-$encoder" 2> /dev/null && fail "ffmpeg's process group $encoder is still running"
  kill -0 "$encoder" 2> /dev/null && fail "ffmpeg ($encoder) is still running"
  return 0
}

case $4 in
encoding)  # SIGTERM after the last step, while ffmpeg writes the video
  earlier_outputs
  env PATH="$fake:$PATH" FAKE_FFMPEG_MODE=encoding FAKE_FFMPEG_MARKER="$work/marker" \
    "$vipro" run $small --set seed=5 --out "$out" > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/marker"
  signal_and_wait TERM "$pid"
  grep -q "interrupted after the last step" "$work.err" || fail "no message about the interrupt"
  unchanged
  encoder_gone
  echo "SIGTERM while the video was encoded: exit 130, earlier outputs unchanged, ffmpeg killed" ;;
ctrl-c)  # SIGINT to the whole process group (a terminal's Ctrl-C) while ffmpeg writes the video
  earlier_outputs
  env PATH="$fake:$PATH" FAKE_FFMPEG_MODE=encoding FAKE_FFMPEG_MARKER="$work/marker" \
    setsid "$vipro" run $small --set seed=5 --out "$out" > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/marker"
  [ "$(ps -o pgid= -p "$pid" | tr -d ' ')" = "$pid" ] || fail "setsid did not make vipro a group leader"
  signal_and_wait INT "-$pid"
  grep -q "ffmpeg failed" "$work.err" && fail "reported as an ffmpeg failure"
  grep -q "interrupted" "$work.err" || fail "no message about the interrupt"
  unchanged
  encoder_gone
  echo "Ctrl-C to the group while the video was encoded: exit 130, 'interrupted', ffmpeg killed by vipro" ;;
stuck)  # SIGTERM while the write to an ffmpeg that stopped reading blocks
  earlier_outputs
  env PATH="$fake:$PATH" FAKE_FFMPEG_MODE=stuck FAKE_FFMPEG_MARKER="$work/marker" \
    "$vipro" run $small --set steps=100000 --set seed=5 --out "$out" > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/marker"  # the pipe is full: vipro's writer waits on it
  signal_and_wait TERM "$pid"
  grep -q "interrupted" "$work.err" || fail "no message about the interrupt"
  unchanged
  encoder_gone
  echo "SIGTERM with the pipe to ffmpeg full: exit 130, earlier outputs unchanged, ffmpeg killed" ;;
figures)  # SIGTERM after the last step, while the figures are drawn (graph.csv is written just before)
  earlier_outputs
  "$vipro" run --set steps=20000 --set render.frames=false --set render.video=false --out "$out" \
    > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/.out.*.staging/graph.csv"
  signal_and_wait TERM "$pid"
  grep -q "interrupted after the last step" "$work.err" || fail "no message about the interrupt"
  unchanged
  echo "SIGTERM while the figures were drawn: exit 130, earlier outputs unchanged" ;;
load)  # SIGTERM while the scene loads: a random graph redrawn up to 10^6 times
  "$vipro" run --no-render --set physics.enabled=false --set network.topology=random --set network.agents=300 \
    --set network.p=0.0001 --set network.max_tries=1000000 --out "$out" > /dev/null 2> "$work.err" &
  pid=$!
  wait_cpu 30
  signal_and_wait TERM "$pid"
  nothing_written
  echo "SIGTERM while a random graph was redrawn: exit 130, nothing written" ;;
sweep-count)  # 10^14 runs are refused from the lists' lengths, without making their values
  # the plan of two lists of 10^7 values took 900 MB before it was lazy; 600 MB of address space
  # is enough for vipro otherwise (skipped where it is not, as under a sanitizer)
  ( ulimit -v 600000; exec "$vipro" --version ) > /dev/null 2>&1 || { echo "vipro needs more than 600 MB: skipped"; exit 77; }
  ( ulimit -v 600000; exec "$vipro" sweep --vary seed=0:9999999 --vary network.delay=0:9999999 \
      --out "$work/s.csv" ) 2> "$work.err"
  rc=$?
  cat "$work.err"
  [ $rc -eq 2 ] || fail "exit $rc, expected 2"
  grep -q "more than 10^8 runs" "$work.err" || fail "no message about the run count"
  [ -z "$(ls -A "$work")" ] || { ls -A "$work"; fail "something was written"; }
  echo "10^14 runs refused under a 600 MB address space, nothing written" ;;
sweep-seeds)  # --vary seed=0:9999999: the runs start at once, and SIGTERM keeps the rows
  "$vipro" sweep "$(dirname "$0")/../../scenes/paper/01-constant-d00.toml" --set physics.enabled=false \
    --vary seed=0:9999999 --jobs 1 --out "$work/s.csv" > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/s.csv.partial"
  signal_and_wait TERM "$pid"
  grep -q "interrupted: [0-9]* of 10000000 runs are in .*--resume continues" "$work.err" || fail "no message about the kept rows"
  echo "10^7 seeds validated by their ends: the runs started; SIGTERM: exit 130, rows kept" ;;
sweep-long-run)  # SIGTERM while a sweep's run of 10^8 steps is in progress: it ends at its next step
  "$vipro" sweep "$(dirname "$0")/../../scenes/paper/01-constant-d00.toml" --set physics.enabled=false \
    --set steps=100000000 --vary seed=1:2 --jobs 1 --out "$work/s.csv" > /dev/null 2> "$work.err" &
  pid=$!
  wait_file "$work/s.csv.partial"
  signal_and_wait TERM "$pid"
  grep -q "interrupted: 0 of 2 runs are in .*--resume continues" "$work.err" || fail "no message about the kept rows"
  echo "SIGTERM inside a run of 10^8 steps: exit 130, the sweep resumable" ;;
sweep-validate)  # SIGTERM while 10^7 seeds of a random graph are validated (a graph each)
  "$vipro" sweep --set physics.enabled=false --set network.topology=random --vary seed=0:9999999 --jobs 1 \
    --out "$work/s.csv" > /dev/null 2> "$work.err" &
  pid=$!
  wait_cpu 50
  signal_and_wait TERM "$pid"
  nothing_written
  echo "SIGTERM while 10^7 random graphs were validated: exit 130, nothing written" ;;
*) fail "unknown case $4" ;;
esac
