# A disk whose receivers on one rank pass the link limit (memory_limit_gib) mid-run, over 2 MPI
# ranks: every rank stops (none waits for the others: the test would time out), mpirun exits 1,
# the limit's message is printed once (by rank 0, whichever rank hit it), and the output folder
# an earlier run left is as it was, with no staging folder beside it. 0.000117 GiB: about 970 links
# at a disk link's 108 B (src/scene/link_bytes.cpp) beside the history, where the swarm reaches 1972.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_vipro("the earlier run" "${VIPRO}" run "${SCENE}" --set steps=3 --no-render --quiet --out "${WORK}/out")
file(READ "${WORK}/out/states.csv" before)
execute_process(COMMAND "${MPIEXEC}" -np 2 --oversubscribe --allow-run-as-root "${VIPRO}" run "${SCENE}"
    --set memory_limit_gib=0.000117 --no-render --quiet --out "${WORK}/out"
  RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "mpirun exited ${rc}, expected 1\n${err}")
endif()
printed_once("the link limit" "the receivers would hold [0-9]+ links, more than memory_limit_gib allows" "${err}")
file(READ "${WORK}/out/states.csv" after)
if(NOT after STREQUAL before)
  message(FATAL_ERROR "the earlier run's states.csv changed")
endif()
only_output_beside("the link limit" "${WORK}")
