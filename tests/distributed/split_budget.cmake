# The memory budget holds per rank under mpirun (docs/distributed.md): a ring that one process may
# not hold under memory_limit_gib runs over 2 ranks (and the single process's refusal says so); at a
# lower limit the split run is refused with exit 2, the message once, how many ranks it needs, and
# nothing written.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
set(ring --no-render --quiet --set physics.enabled=false --set network.agents=10000 --set network.delay=30 --set steps=5)
set(mpi "${MPIEXEC}" -np 2 --oversubscribe --allow-run-as-root)
file(REMOVE_RECURSE "${WORK}")

execute_process(COMMAND "${VIPRO}" run ${ring} --set memory_limit_gib=0.002 --out "${WORK}/one"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "this run needs about .* GiB.*above memory_limit_gib = 0.002.*or split it over 2 MPI ranks")
  message(FATAL_ERROR "one process under 0.002 GiB: exited ${rc}, expected 2 and the ranks it needs:\n${err}")
endif()
run_vipro("mpirun -np 2 under 0.002 GiB" ${mpi} "${VIPRO}" run ${ring} --set memory_limit_gib=0.002 --out "${WORK}/two")
if(NOT EXISTS "${WORK}/two/metrics.json")
  message(FATAL_ERROR "the split run under 0.002 GiB wrote no metrics.json")
endif()

execute_process(COMMAND ${mpi} "${VIPRO}" run ${ring} --set memory_limit_gib=0.001 --out "${WORK}/refused"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
refused_once("mpirun -np 2 under 0.001 GiB" "${rc}" "${err}"
  "over 2 MPI ranks each rank needs about .* GiB \\(the whole graph and x\\(0\\) it loads first: .* GiB; then its block's delay history and links: .* GiB\\), above memory_limit_gib = 0.001, which holds per rank.*split it over 4 MPI ranks"
  "each rank needs about" "${WORK}/refused")
