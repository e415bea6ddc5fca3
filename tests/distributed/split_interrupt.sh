#!/bin/sh
# SIGINT to a run split over 2 MPI ranks (docs/distributed.md, "Interrupts"), as tests/cli's
# interrupts.sh does for one process: the earlier outputs byte for byte, no staging folder left.
#   rank:   SIGINT to one rank (what srun and a signal to the job's processes do): every rank stops at
#           the same row, rank 0 removes its staging folder, and mpirun exits 130
#   mpirun: SIGINT to mpirun (a terminal's Ctrl-C): OpenMPI does not forward SIGINT; mpirun sends its
#           ranks SIGTERM, which stops them the same way, and exits 1 itself (OpenMPI's choice)
# Each case waits for a marker of its phase (the staging folder, CPU time of the rank) rather than
# a fixed time, and a watchdog kills a job that ignores the signal, which fails the case.
#   split_interrupt.sh VIPRO MPIEXEC WORKDIR CASE
set -u
vipro=$1
mpiexec=$2
work=$3/split-interrupt-$4
rm -rf "$work" "$work.err"
mkdir -p "$work"
out=$work/out
patience=120  # bounds for a hang on a loaded machine, not a measure of speed
fail() {
  echo "FAIL: $*"
  [ -n "${pid:-}" ] && kill -KILL "$pid" 2> /dev/null
  exit 1
}
sums() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs sha256sum); }
mpi="$mpiexec -np 2 --oversubscribe --allow-run-as-root"
scene="--no-render --set physics.enabled=false --set network.agents=2000 --set network.delay=5"

# the earlier outputs (one process: the same files, without a second mpirun's start-up)
"$vipro" run --quiet $scene --set steps=50 --out "$out" || fail "the first run failed"
sums "$out" > "$work/before"

$mpi "$vipro" run --quiet $scene --set steps=100000000 --set output.every=1000000 --out "$out" 2> "$work.err" &
pid=$!
deadline=$(($(date +%s) + patience))
# rank 0 has loaded the scene and made its staging folder beside the target
until ls -A "$work" | grep -q staging; do
  [ "$(date +%s)" -gt $deadline ] && fail "no staging folder appeared in $patience s"
  kill -0 "$pid" 2> /dev/null || { cat "$work.err"; fail "mpirun ended before the run began"; }
  sleep 0.01
done
# rank 1 (by its environment), and 0.2 s more of its CPU time: past its own load, in the run
rank1=
for p in $(pgrep -P "$pid"); do
  tr '\0' '\n' < /proc/$p/environ 2> /dev/null | grep -q '^OMPI_COMM_WORLD_RANK=1$' && rank1=$p
done
[ -n "$rank1" ] || fail "no rank 1 among mpirun's children"
ticks() { awk '{ print $14 + $15 }' /proc/$rank1/stat 2> /dev/null || echo 0; }
goal=$(($(ticks) + 20))
while [ "$(ticks)" -lt $goal ]; do
  [ "$(date +%s)" -gt $deadline ] && fail "rank 1 did not reach the run in $patience s"
  kill -0 "$pid" 2> /dev/null || fail "mpirun ended before rank 1 reached the run"
  sleep 0.01
done

case $4 in
  rank) kill -INT "$rank1"; expected=130 ;;
  mpirun) kill -INT "$pid"; expected=1 ;;
  *) fail "no such case $4" ;;
esac
(sleep $patience; kill -KILL "$pid" 2> /dev/null) > /dev/null 2>&1 &
dog=$!
wait "$pid"
rc=$?
kill "$dog" 2> /dev/null
cat "$work.err"
[ $rc -ne 137 ] || { pid=; fail "the job ignored SIGINT: still running $patience s later"; }
[ $rc -eq $expected ] || fail "mpirun exited $rc after SIGINT to $4, expected $expected"
grep -q "interrupted at step" "$work.err" || fail "no message about the interrupt"
sums "$out" > "$work/after"
cmp -s "$work/before" "$work/after" || { diff "$work/before" "$work/after"; fail "the earlier outputs changed"; }
# mpirun kills its ranks 1 s after its own SIGTERM (odls_base_sigkill_timeout): a rank the load
# keeps from its cleanup that long leaves its staging folder, which the next run into $out removes.
# SIGINT to a rank has mpirun wait: rank 0 has removed it before any rank exits.
if [ "$4" = rank ] || [ -z "$(ls -A "$work" | grep staging)" ]; then
  ls -A "$work" | grep -q "staging\|incomplete" && { ls -A "$work"; fail "a staging folder or OUT.incomplete was left"; }
else
  echo "note: mpirun killed rank 0 before it removed its staging folder (a loaded machine)"
  $mpi "$vipro" run --quiet $scene --set steps=5 --out "$out" || fail "the next run into $out failed"
  ls -A "$work" | grep -q staging && { ls -A "$work"; fail "the next run left the stale staging folder"; }
fi
echo "ok: SIGINT to $4, mpirun exit $rc, $out as it was"
